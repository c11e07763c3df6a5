<!-- The form blockId:id:sync, naming this block. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<gaze id="g" target="left" start="0.5"/>
<faceLexeme id="f" lexeme="RAISE_BROWS" start="corpus:g:relax"/>
</bml>
