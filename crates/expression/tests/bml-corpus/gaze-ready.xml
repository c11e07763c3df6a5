<!-- gaze placed by its ready point: earlier points go back by the default gaps. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<gaze id="g" target="left" ready="1"/>
</bml>
