<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="f">
  <gaze id="a" target="left" start="b:end+1e308"/>
  <gaze id="b" target="left" start="a:start-1e308"/>
  <head id="h" lexeme="NOD" repetition="100" start="0" end="1e-300"/>
  <speech id="s" start="3600"><text>a<sync id="m"/><sync id="n"/></text></speech>
  <ff:emotion id="e" name="anger" start="s:m" attackPeak="s:n" relax="s:end" end="s:end+0"/>
  <faceShift id="x" lexeme="OPEN_MOUTH" start="1e9"/>
  <constraint><synchronize ref="s:m"><sync ref="h:stroke-1e9"/></synchronize></constraint>
</bml>
