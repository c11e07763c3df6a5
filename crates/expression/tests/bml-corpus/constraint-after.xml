<!-- <after>: the nod starts no earlier than the gaze ends, so the free nod moves there. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<gaze id="g" target="left" start="0"/>
<head id="h" lexeme="NOD"/>
<constraint id="c">
  <after ref="g:end"><sync ref="h:start"/></after>
</constraint>
</bml>
