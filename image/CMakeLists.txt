# image/: image files. tessera_image (static): the PNG encoder and image I/O
# (writing a Framebuffer's planes, reading images back); the OpenImageIO
# formats (EXR, TIFF) through the codec module, loaded on first use:
#   tessera_image_codec  MODULE libtessera_image_codec.so (oiio_codec.cpp): the
#                        only target that links OpenImageIO; links no other
#                        Tessera library (so it needs no position-independent
#                        static libraries and nothing of the executable).
#   tessera_codec        static: the loader (dlopen on first use) and the
#                        table's types; what scenes/ and compare/ link.
# The module lies in <build>/<libdir>/tessera/ and <prefix>/<libdir>/tessera/,
# so that <bin>/TESSERA_CODEC_RELATIVE_DIR finds it in both trees.
set(TESSERA_CODEC_DIR ${CMAKE_INSTALL_LIBDIR}/tessera)
file(RELATIVE_PATH TESSERA_CODEC_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/tessera)

add_library(tessera_image_codec MODULE oiio_codec.cpp)
target_include_directories(tessera_image_codec PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_image_codec PRIVATE PkgConfig::OpenImageIO tessera_warnings)
set_target_properties(tessera_image_codec PROPERTIES
  PREFIX "lib"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${TESSERA_CODEC_DIR})
install(TARGETS tessera_image_codec LIBRARY DESTINATION ${TESSERA_CODEC_DIR})

add_library(tessera_codec codec_loader.cpp)
target_include_directories(tessera_codec PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tessera>)
target_link_libraries(tessera_codec PRIVATE ${CMAKE_DL_LIBS} tessera_warnings)
target_compile_definitions(tessera_codec PRIVATE
  TESSERA_CODEC_RELATIVE_DIR="${TESSERA_CODEC_RELATIVE_DIR}"
  TESSERA_CODEC_INSTALL_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/tessera")
# Whatever links the loader gets the module built too.
add_dependencies(tessera_codec tessera_image_codec)

add_library(tessera_image image_io.cpp png_encoder.cpp)
target_link_libraries(tessera_image PUBLIC tessera_raster tessera_cli PRIVATE tessera_codec ZLIB::ZLIB tessera_warnings)
