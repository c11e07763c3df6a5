<!-- A faceLexeme with no sync given starts with the block and runs its default gaps. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<faceLexeme id="f" lexeme="RAISE_BROWS"/>
</bml>
