<!-- <synchronize>: the brows' attackPeak on the nod's stroke. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<head id="h" lexeme="NOD" start="1"/>
<faceLexeme id="f" lexeme="RAISE_BROWS"/>
<constraint id="c">
  <synchronize ref="h:stroke"><sync ref="f:attackPeak"/></synchronize>
</constraint>
</bml>
