<!-- <before>: the wait ends no later than the shift starts, so the free shift moves to the wait's end. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<wait id="w" start="0.5" duration="1"/>
<gazeShift id="s" target="down"/>
<constraint id="c">
  <before ref="s:start"><sync ref="w:end"/></before>
</constraint>
</bml>
