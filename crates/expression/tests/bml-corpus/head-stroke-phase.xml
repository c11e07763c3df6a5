<!-- strokeStart and strokeEnd given: the stroke halves them; ready, relax and the ends follow. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<head id="h" lexeme="NOD" strokeStart="1" strokeEnd="2"/>
</bml>
