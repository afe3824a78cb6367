paraview_add_plugin(VDLS
  VERSION             "${PROJECT_VERSION}"
  MODULES             VDLS::Filters VDLS::Rendering
  SERVER_MANAGER_XML  VDLS.xml
  XML_DOCUMENTATION   OFF)
