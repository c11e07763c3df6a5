<!-- Greta's FML-APML emotion, start and end given. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<emotion id="e" type="fear" start="1" end="2.6"/>
</bml>
