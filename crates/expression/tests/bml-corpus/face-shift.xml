<!-- faceShift: start and end. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<faceShift id="s" lexeme="RAISE_MOUTH_CORNERS" start="0.5"/>
</bml>
