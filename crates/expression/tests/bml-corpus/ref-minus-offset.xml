<!-- The form id:sync-offset, placing an end. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<wait id="w" start="0" duration="3"/>
<gazeShift id="s" target="up" end="w:end-0.5"/>
</bml>
