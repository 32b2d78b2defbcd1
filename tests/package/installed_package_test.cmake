# installed_package_test.cmake — the body of InstalledPackageBuildsTheExample
# (tests/package/CMakeLists.txt passes the variables):
#   1. cmake --install BUILD_DIR into WORK_DIR/prefix;
#   2. the exported Tessera::raster and Tessera::shading link no image, mesh
#      or JSON library;
#      (the export's interface, and the link line of a consumer that asks
#      for the raster and shading components only), and an unknown
#      component is refused by name;
#   3. the installed `tessera` renders (it finds the installed image module);
#      examples/ configured with CMAKE_PREFIX_PATH=WORK_DIR/prefix, built, run;
#   4. CHECKER passes on the image it wrote;
#   5. a shared library linking the installed static libraries (they are
#      position-independent code), and a program using it, built and run.
foreach(var BUILD_DIR EXAMPLE_DIR WORK_DIR GENERATOR CXX_COMPILER CHECKER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "installed_package_test.cmake: -D${var}=... is required")
  endif()
endforeach()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}): ${ARGN}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# 2. The export file as installed; each target's properties are one
# set_target_properties(Tessera::x PROPERTIES ...) call ending in ")".
file(GLOB exports ${prefix}/lib*/cmake/Tessera/TesseraTargets.cmake)
if(NOT exports)
  message(FATAL_ERROR "no TesseraTargets.cmake under ${prefix}/lib*/cmake/Tessera")
endif()
file(READ ${exports} text)
foreach(target raster shading)
  string(REGEX MATCH "set_target_properties\\(Tessera::${target} PROPERTIES[^)]*\\)" block "${text}")
  string(REGEX MATCH "INTERFACE_LINK_LIBRARIES \"[^\"]*\"" links "${block}")
  if(links STREQUAL "")
    message(FATAL_ERROR "${exports}: no INTERFACE_LINK_LIBRARIES for Tessera::${target}")
  endif()
  if(links MATCHES "OpenImageIO|assimp|nlohmann")
    message(FATAL_ERROR "${exports}: Tessera::${target} drags in an I/O library: ${links}")
  endif()
  message("Tessera::${target}: ${links}")
endforeach()

set(launcher "")
if(CXX_COMPILER_LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER})
endif()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

# A consumer of the raster and shading components only, configured (not
# built): the config must not look for the I/O libraries, and the generated
# link line of a program using Tessera::shading must not name them.
set(core ${WORK_DIR}/core-consumer)
file(WRITE ${core}/main.cpp "int main() { return 0; }\n")
file(WRITE ${core}/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.22)
project(CoreConsumer LANGUAGES CXX)
find_package(Tessera REQUIRED COMPONENTS raster shading)
if(TARGET PkgConfig::OpenImageIO OR TARGET assimp::assimp OR TARGET nlohmann_json::nlohmann_json)
  message(FATAL_ERROR "find_package(Tessera COMPONENTS raster shading) looked for the I/O libraries")
endif()
add_executable(core main.cpp)
target_link_libraries(core PRIVATE Tessera::shading)
]=])
run("configure a raster+shading consumer" ${CMAKE_COMMAND} -S ${core} -B ${core}/build -G Ninja
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix})
file(READ ${core}/build/build.ninja ninja)
if(NOT ninja MATCHES "libtessera_raster\\.a")
  message(FATAL_ERROR "${core}/build/build.ninja: the consumer does not link libtessera_raster.a")
endif()
if(ninja MATCHES "OpenImageIO|assimp|nlohmann")
  message(FATAL_ERROR "${core}/build/build.ninja: a Tessera::shading consumer links an I/O library")
endif()
file(WRITE ${core}/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.22)
project(BadComponent LANGUAGES NONE)
find_package(Tessera REQUIRED COMPONENTS rastr)
]=])
execute_process(COMMAND ${CMAKE_COMMAND} -S ${core} -B ${core}/build-bad -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(rc EQUAL 0 OR NOT out MATCHES "unknown component 'rastr'")
  message(FATAL_ERROR "find_package(Tessera COMPONENTS rastr): expected a refusal naming 'rastr', got (${rc}):\n${out}")
endif()

# The installed tool finds the image module in PREFIX/lib*/tessera/ (beside
# its bin/: image/image_codec.h), with the build tree out of the picture.
file(GLOB module ${prefix}/lib*/tessera/libtessera_image_codec.so)
if(NOT module)
  message(FATAL_ERROR "no libtessera_image_codec.so under ${prefix}/lib*/tessera")
endif()
run("render with the installed tessera" ${prefix}/bin/tessera render -o ${WORK_DIR}/installed-tool.png --size 8x8)
if(NOT EXISTS ${WORK_DIR}/installed-tool.png)
  message(FATAL_ERROR "the installed tessera wrote no image")
endif()

# 3. The example, as a user outside the source tree builds it (it finds the
# image module through the RUNPATH that Tessera::codec gives its link).
run("configure examples/" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher}
    -DCMAKE_PREFIX_PATH=${prefix})
run("build examples/" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run the example" ${WORK_DIR}/build/tessera-example-normals ${WORK_DIR}/normals.png)

# 4. Its pixels against the exact sphere.
run("check the image" ${CHECKER} ${WORK_DIR}/normals.png)

# 5. (With TESSERA_PIC, the default.) A shared library (a plugin, say) that links the installed static
# libraries: every object it pulls in must be position-independent code, or
# the link fails ("relocation R_X86_64_32 ... recompile with -fPIC"). It
# calls into raster and shading (the ISA kernels included), scenes, cli,
# reference, compare and glsl, so that objects of every library are pulled
# in; the program checks what it computed: the default scene's sphere covers
# as many pixels rasterized as in the analytic truth (within 2 %, the edge
# pixels), the two images agree to over 30 dB where both cover, and one
# GLSL program is emitted for its one object.
if(NOT PIC)
  message("TESSERA_PIC is off: the libraries are not position-independent, no shared library is built")
  return()
endif()
set(shared ${WORK_DIR}/shared-consumer)
file(WRITE ${shared}/plugin.cpp [=[
#include <cstdint>
#include <vector>

#include "cli/output_file.h"
#include "compare/image_compare.h"
#include "glsl/emitter.h"
#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "reference/truth_renderer.h"
#include "scenes/default_scene.h"
#include "scenes/render.h"

using namespace tessera;

namespace {
compare::Image rgb(const raster::Framebuffer& fb) {
  compare::Image image;
  image.width = fb.width();
  image.height = fb.height();
  image.channels = 3;
  image.channelNames = {"R", "G", "B"};
  for (const glm::vec4& c : fb.colors()) image.pixels.insert(image.pixels.end(), {c.r, c.g, c.b});
  return image;
}
}  // namespace

extern "C" __attribute__((visibility("default"))) int pluginCoverage(long* rasterized, long* truth, double* psnr) {
  scenes::Scene scene = scenes::defaultScene();
  scenes::setImageSize(scene, 64, 48);
  scenes::prepareObjects(scene);
  raster::Renderer renderer(raster::RenderOptions{1, raster::kDefaultTileSize});
  raster::Framebuffer fb(64, 48);
  scenes::renderScene(scene, renderer, fb);
  raster::Framebuffer exact(64, 48, raster::PrimitiveIdPlane::No);
  reference::TruthRenderer(scene).render(exact, 1);
  compare::Mask both{64, 48, std::vector<std::uint8_t>(64 * 48, 0)};
  *rasterized = *truth = 0;
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      const bool r = fb.primitiveId(x, y) != raster::kNoPrimitive, t = reference::truthCovers(exact, x, y);
      *rasterized += r;
      *truth += t;
      both.covered[std::size_t(y) * 64 + std::size_t(x)] = r && t;
    }
  }
  const compare::Image a = rgb(exact), b = rgb(fb);
  const double thresholds[] = {1.0 / 255.0};
  *psnr = compare::computeStats(a, b, both, compare::findNonFiniteMismatches(a, b, both), thresholds).overall.psnr;
  const cli::PathRole outputs[] = {{"-o", "a.png"}, {"--json", "b.json"}};
  if (cli::findPathConflict(outputs, {})) return -1;
  return int(glsl::emitScene(scene).size());
}
]=])
file(WRITE ${shared}/main.cpp [=[
#include <cstdio>
#include <cstdlib>

extern "C" int pluginCoverage(long* rasterized, long* truth, double* psnr);

int main() {
  long rasterized = 0, truth = 0;
  double psnr = 0;
  const int programs = pluginCoverage(&rasterized, &truth, &psnr);
  std::printf("through the shared library: %ld pixels rasterized, %ld covered by the truth, %.1f dB, %d program(s)\n",
              rasterized, truth, psnr, programs);
  const bool ok = programs == 1 && truth > 0 && std::labs(rasterized - truth) * 50 <= truth && psnr > 30;
  return ok ? 0 : 1;
}
]=])
file(WRITE ${shared}/CMakeLists.txt [=[
cmake_minimum_required(VERSION 3.22)
project(SharedConsumer LANGUAGES CXX)
find_package(Tessera REQUIRED)
add_library(tessera_plugin SHARED plugin.cpp)
target_compile_features(tessera_plugin PRIVATE cxx_std_20)
target_link_libraries(tessera_plugin PRIVATE Tessera::reference Tessera::compare Tessera::glsl)
add_executable(plugin_user main.cpp)
target_link_libraries(plugin_user PRIVATE tessera_plugin)
]=])
run("configure a shared-library consumer" ${CMAKE_COMMAND} -S ${shared} -B ${shared}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} ${launcher} -DCMAKE_PREFIX_PATH=${prefix})
run("build the shared library and its program" ${CMAKE_COMMAND} --build ${shared}/build)
run("run the program" ${shared}/build/plugin_user)
