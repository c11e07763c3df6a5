<!-- The form id:sync+offset. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<faceLexeme id="f" lexeme="OPEN_MOUTH" start="1"/>
<faceLexeme id="g" lexeme="WIDEN_EYES" start="f:relax+0.5"/>
</bml>
