<?xml version="1.0" encoding="UTF-8"?>
<!-- shared-mime-info types of RUTH Workbench's own files (installed by ruth-workbench with its install-desktop option) -->
<mime-info xmlns="http://www.freedesktop.org/standards/shared-mime-info">
  <mime-type type="application/x-ruth-workbench">
    <comment>RUTH Workbench document</comment>
    <sub-class-of type="application/json"/>
    <glob pattern="*.ruthwb"/>
    <magic priority="60">
      <match type="string" value="&quot;format&quot;: &quot;ruth-workbench&quot;" offset="0:64"/>
    </magic>
    <icon name="ruth-workbench"/>
  </mime-type>
  <mime-type type="application/x-ruth-markup">
    <comment>RUTH markup (annotated text)</comment>
    <sub-class-of type="text/plain"/>
    <glob pattern="*.ruth"/>
    <icon name="ruth-workbench"/>
  </mime-type>
</mime-info>
