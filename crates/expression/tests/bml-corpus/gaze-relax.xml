<!-- gaze placed by relax alone. -->
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ff="urn:fuzzyface:bml" id="corpus">
<gaze id="g" target="up" relax="3"/>
</bml>
