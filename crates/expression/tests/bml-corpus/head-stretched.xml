<!-- A head shake given start and end: its 0.6 s of default gaps stretch to 1.2 s. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<head id="h" lexeme="SHAKE" start="0" end="1.2"/>
</bml>
