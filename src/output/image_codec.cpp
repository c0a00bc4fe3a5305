#include "output/image_codec.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <filesystem>
#include <system_error>

#include "core/error.hpp"

namespace aeoss::codec {

namespace {

/// Where the module is looked for: where the build put it, then beside the running
/// executable (a build tree or an installed tree moved elsewhere).
std::vector<std::filesystem::path> candidates() {
  std::vector<std::filesystem::path> paths{AEOSS_IMAGE_CODEC_MODULE};
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    paths.push_back(self.parent_path() /
                    std::filesystem::path(AEOSS_IMAGE_CODEC_MODULE).filename());
  return paths;
}

const Codec& load() {
  std::string why;
  for (const std::filesystem::path& path : candidates()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) {
      why += fmt::format("{}: not found; ", path.string());
      continue;
    }
    // Never closed: the codec lives as long as the process. Functions are bound on first
    // call, as they were when the executable linked OpenImageIO: binding all of its
    // libraries' at once (RTLD_NOW) cost a TIFF render more.
    void* module = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
    if (module == nullptr) {
      const char* e = dlerror();
      why += fmt::format("{}: {}; ", path.string(), e ? e : "dlopen failed");
      continue;
    }
    using Entry = const Codec* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(module, "aeoss_image_codec_entry"));
    if (entry == nullptr) {
      why += fmt::format("{}: no entry point aeoss_image_codec_entry; ", path.string());
      continue;
    }
    return *entry();
  }
  if (why.size() >= 2) why.resize(why.size() - 2);
  throw OutputError("cannot load the image codec module (OpenImageIO): " + why);
}

}  // namespace

const Codec& image_codec() {
  static const Codec& codec = load();
  return codec;
}

}  // namespace aeoss::codec
