# annotation/: ELAN (.eaf) and ANVIL (.anvil) files read into phases and imported into the
# phase index. The only module that links Xerces-C++; nothing on the read path does.
file(GLOB annotation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_annotation SOURCES ${annotation_sources}
  PUBLIC_DEPS mocapdb_query
  PRIVATE_DEPS XercesC::XercesC)
