<!-- A head nod of 2 repetitions: the stroke phase is 0.6 x 2 - 0.2 s. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<head id="h" lexeme="NOD" repetition="2" start="0.5"/>
</bml>
