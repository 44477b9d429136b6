# features/: motion-matching pose features (spec/features.md): the schema, joint roles
# bound to a skeleton, the extractor, and the features section stored in the database.
file(GLOB features_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
mocapdb_module(mocapdb_features SOURCES ${features_sources}
  PUBLIC_DEPS mocapdb_engine
  PRIVATE_DEPS Eigen3::Eigen)
