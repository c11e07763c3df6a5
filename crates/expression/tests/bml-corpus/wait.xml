<!-- wait: its duration. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<wait id="w" start="0.5" duration="2"/>
</bml>
