// codec_loader.cpp — finds and loads libtessera_image_codec.so once; see
// image_codec.h for the search order.
#include "image/image_codec.h"

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#ifndef TESSERA_CODEC_RELATIVE_DIR
#error "TESSERA_CODEC_RELATIVE_DIR (bin/ -> lib/tessera/, set by codec/CMakeLists.txt) is not defined"
#endif
#ifndef TESSERA_CODEC_INSTALL_DIR
#error "TESSERA_CODEC_INSTALL_DIR (the install prefix's lib/tessera/) is not defined"
#endif

namespace tessera::codec {
namespace {

namespace fs = std::filesystem;

// Tries one candidate: the table, or nullptr with `why` saying what failed.
const Codec* tryLoad(const std::string& path, std::string& why) {
  // RTLD_LOCAL: OpenImageIO's symbols stay the module's; RTLD_NOW: a missing
  // library shows here, not at the first write.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* error = dlerror();
    why = error != nullptr ? error : "dlopen failed";
    return nullptr;
  }
  const auto entry = reinterpret_cast<CodecEntryPoint>(dlsym(handle, kCodecEntryPoint));
  const Codec* table = entry != nullptr ? entry(kCodecVersion) : nullptr;
  if (table == nullptr || table->version != kCodecVersion) {
    why = entry == nullptr ? std::string("no symbol ") + kCodecEntryPoint
                           : "a module of another version (this build wants " + std::to_string(kCodecVersion) + ")";
    dlclose(handle);
    return nullptr;
  }
  return table;  // the handle stays open for the process's life
}

const Codec* loadCodec(std::string& failures) {
  std::vector<std::string> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back((exe.parent_path() / TESSERA_CODEC_RELATIVE_DIR / kCodecModuleName).lexically_normal().string());
    candidates.push_back((exe.parent_path() / kCodecModuleName).string());
  }
  candidates.push_back((fs::path(TESSERA_CODEC_INSTALL_DIR) / kCodecModuleName).string());
  candidates.push_back(kCodecModuleName);  // no slash: dlopen's own search (RUNPATH, LD_LIBRARY_PATH, ...)
  for (const std::string& path : candidates) {
    // A path that does not exist is skipped quietly: dlopen's message for it
    // says no more than "not found".
    const bool bare = path.find('/') == std::string::npos;
    if (!bare && !fs::exists(path, ec)) {
      failures += (failures.empty() ? " " : "; ") + path + ": not found";
      continue;
    }
    std::string why;
    if (const Codec* table = tryLoad(path, why)) return table;
    failures += (failures.empty() ? " " : "; ") + (bare ? path + " (dlopen's search: RUNPATH, LD_LIBRARY_PATH, ld.so.cache)" : path) + ": " + why;
  }
  return nullptr;
}

}  // namespace

const Codec& imageCodec() {
  static std::once_flag once;
  static const Codec* table = nullptr;
  static std::string failures;
  std::call_once(once, [] { table = loadCodec(failures); });
  if (table == nullptr) {
    throw CodecUnavailable(std::string("cannot load the image module ") + kCodecModuleName +
                           " (image files are read and written through it; reinstall Tessera, or build the "
                           "tessera_image_codec target); looked in:" + failures);
  }
  return *table;
}

}  // namespace tessera::codec
