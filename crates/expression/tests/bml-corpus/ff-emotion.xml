<!-- The extension's emotion, every point given. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<ff:emotion id="e" name="anger" intensity="0.7" start="0.5" attackPeak="1" relax="2" end="3"/>
</bml>
