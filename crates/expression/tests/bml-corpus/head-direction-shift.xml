<!-- headDirectionShift: start and end. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<headDirectionShift id="t" target="left" start="1" end="2"/>
</bml>
