<!-- gazeShift: start and end. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<gazeShift id="g" target="right" start="2"/>
</bml>
