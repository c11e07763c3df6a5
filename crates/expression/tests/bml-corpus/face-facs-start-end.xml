<!-- faceFacs with start and end: the points between stretch (here by 1). -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<faceFacs id="a" au="12" start="1" end="2.6"/>
</bml>
