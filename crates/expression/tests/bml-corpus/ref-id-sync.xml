<!-- The form id:sync: the nod's stroke on the gaze's ready point. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<gaze id="g" target="left" start="1"/>
<head id="h" lexeme="NOD" stroke="g:ready"/>
</bml>
