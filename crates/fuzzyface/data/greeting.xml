<?xml version="1.0" encoding="UTF-8"?>
<!-- A BML 1.0 block for `fuzzyface animate greeting.xml` and
     `fuzzyface bml schedule greeting.xml`: a tutor greets, glad to see you.
     Behaviours line up by sync points: the nod's stroke and the smile's peak
     fall on the marker `tm1` in the speech. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml"
     id="greeting" characterId="tutor">
  <speech id="s1" start="0.3">
    <text>Hello there, <sync id="tm1"/>it is good to see you.</text>
  </speech>
  <ff:emotion id="joy" name="happiness" intensity="0.7" start="0" attackPeak="s1:tm1" relax="s1:end" end="s1:end+0.6"/>
  <head id="nod" lexeme="NOD" repetition="2" amount="0.6" stroke="s1:tm1"/>
  <gaze id="look" target="interlocutor" start="s1:start" end="s1:end+0.5"/>
  <faceLexeme id="brows" lexeme="RAISE_BROWS" amount="0.5" start="s1:tm1-0.2" end="s1:end"/>
  <gesture id="wave" lexeme="WAVE" start="s1:start"/>
</bml>
