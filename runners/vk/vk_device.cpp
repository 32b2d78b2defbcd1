// vk_device.cpp — instance, device, memory, buffers and attachments
// (vk_device.h).
#include "vk_device.h"

#include <algorithm>
#include <cstdio>

#include "common/runner.h"

namespace tessera_vk {

using runner::fail;
using runner::NoDevice;

namespace {

const char* resultName(VkResult r) {
  switch (r) {
#define NAME(x) \
  case x: return #x
    NAME(VK_SUCCESS); NAME(VK_NOT_READY); NAME(VK_TIMEOUT); NAME(VK_INCOMPLETE);
    NAME(VK_ERROR_OUT_OF_HOST_MEMORY); NAME(VK_ERROR_OUT_OF_DEVICE_MEMORY);
    NAME(VK_ERROR_INITIALIZATION_FAILED); NAME(VK_ERROR_DEVICE_LOST); NAME(VK_ERROR_MEMORY_MAP_FAILED);
    NAME(VK_ERROR_LAYER_NOT_PRESENT); NAME(VK_ERROR_EXTENSION_NOT_PRESENT); NAME(VK_ERROR_FEATURE_NOT_PRESENT);
    NAME(VK_ERROR_INCOMPATIBLE_DRIVER); NAME(VK_ERROR_TOO_MANY_OBJECTS); NAME(VK_ERROR_FORMAT_NOT_SUPPORTED);
    NAME(VK_ERROR_FRAGMENTED_POOL); NAME(VK_ERROR_UNKNOWN); NAME(VK_ERROR_OUT_OF_POOL_MEMORY);
    NAME(VK_ERROR_INVALID_EXTERNAL_HANDLE); NAME(VK_ERROR_FRAGMENTATION);
#undef NAME
    default: return "an unnamed VkResult";
  }
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  std::uint32_t count = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
  devices.resize(count);
  return devices;
}

std::string versionText(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

const char* typeName(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

// A memory type allowed by `allowed` (VkMemoryRequirements::memoryTypeBits)
// with all of `need`, preferring one that also has `prefer` (Spec, "Device Memory").
std::uint32_t memoryType(const Gpu& gpu, std::uint32_t allowed, VkMemoryPropertyFlags need, VkMemoryPropertyFlags prefer) {
  for (VkMemoryPropertyFlags want : {need | prefer, need}) {
    for (std::uint32_t i = 0; i < gpu.memory.memoryTypeCount; ++i) {
      if ((allowed & (1u << i)) && (gpu.memory.memoryTypes[i].propertyFlags & want) == want) return i;
    }
  }
  fail("no suitable memory type on " + gpu.name);
}

VkDeviceMemory allocate(const Gpu& gpu, const VkMemoryRequirements& req, VkMemoryPropertyFlags need,
                        VkMemoryPropertyFlags prefer, Cleanup& cleanup) {
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = req.size;
  info.memoryTypeIndex = memoryType(gpu, req.memoryTypeBits, need, prefer);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateMemory(gpu.device, &info, nullptr, &memory));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkFreeMemory(device, memory, nullptr); });
  return memory;
}

}  // namespace

void check(VkResult r, const char* call) {
  if (r != VK_SUCCESS) fail(std::string(call) + " failed: " + resultName(r) + " (" + std::to_string(int(r)) + ")");
}

VkInstance createInstance(Cleanup& cleanup) {
  std::uint32_t version = VK_API_VERSION_1_0;
  VK_CHECK(vkEnumerateInstanceVersion(&version));  // a 1.1 loader has it
  if (version < VK_API_VERSION_1_1) throw NoDevice("the Vulkan loader supports 1.0 only; 1.1 is needed");
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "tessera-vk";
  app.apiVersion = VK_API_VERSION_1_1;  // the highest version this program uses
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;  // no layers, no extensions: offscreen needs no surface
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER) throw NoDevice("vkCreateInstance: no Vulkan driver found (VK_ERROR_INCOMPATIBLE_DRIVER)");
  check(r, "vkCreateInstance");
  cleanup.add([=] { vkDestroyInstance(instance, nullptr); });
  return instance;
}

void listDevices() {
  Cleanup cleanup;
  VkInstance instance = VK_NULL_HANDLE;
  try {
    instance = createInstance(cleanup);
  } catch (const NoDevice& e) {
    std::printf("no Vulkan devices (%s)\n", e.what());
    return;
  }
  const std::vector<VkPhysicalDevice> devices = physicalDevices(instance);
  if (devices.empty()) std::printf("no Vulkan devices\n");
  for (std::size_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    VkPhysicalDeviceFeatures f;
    vkGetPhysicalDeviceFeatures(devices[i], &f);
    std::printf("%zu: %s (%s, Vulkan %s%s)\n", i, p.deviceName, typeName(p.deviceType), versionText(p.apiVersion).c_str(),
                f.geometryShader ? "" : ", no geometryShader: no primitive IDs");
  }
}

Gpu openDevice(VkInstance instance, std::uint32_t index, Cleanup& cleanup) {
  const std::vector<VkPhysicalDevice> devices = physicalDevices(instance);
  if (devices.empty()) throw NoDevice("no Vulkan physical device");
  if (index >= devices.size()) runner::noSuchDevice(index, devices.size());
  Gpu gpu;
  gpu.physical = devices[index];
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(gpu.physical, &props);
  gpu.name = props.deviceName;
  gpu.description = "device " + std::to_string(index) + ": " + gpu.name + " (" + typeName(props.deviceType) +
                    ", Vulkan " + versionText(props.apiVersion) + ")";
  // A negative viewport height is core in 1.1 (VK_KHR_maintenance1; Spec, "Controlling the Viewport").
  if (props.apiVersion < VK_API_VERSION_1_1) {
    throw NoDevice(gpu.name + " supports Vulkan " + versionText(props.apiVersion) + "; 1.1 is needed");
  }
  vkGetPhysicalDeviceMemoryProperties(gpu.physical, &gpu.memory);

  std::uint32_t families = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(gpu.physical, &families, nullptr);
  std::vector<VkQueueFamilyProperties> family(families);
  vkGetPhysicalDeviceQueueFamilyProperties(gpu.physical, &families, family.data());
  gpu.queueFamily = families;
  for (std::uint32_t i = 0; i < families; ++i) {
    if (family[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
      gpu.queueFamily = i;
      break;
    }
  }
  if (gpu.queueFamily == families) throw NoDevice(gpu.name + " has no graphics queue");

  VkPhysicalDeviceFeatures supported;
  vkGetPhysicalDeviceFeatures(gpu.physical, &supported);
  VkPhysicalDeviceFeatures enabled{};
  enabled.geometryShader = supported.geometryShader;  // for gl_PrimitiveID in the fragment shader
  gpu.primitiveIds = supported.geometryShader;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = gpu.queueFamily;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  info.pEnabledFeatures = &enabled;
  VK_CHECK(vkCreateDevice(gpu.physical, &info, nullptr, &gpu.device));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyDevice(device, nullptr); });
  vkGetDeviceQueue(gpu.device, gpu.queueFamily, 0, &gpu.queue);
  return gpu;
}

Buffer createBuffer(const Gpu& gpu, VkDeviceSize size, VkBufferUsageFlags usage, Cleanup& cleanup) {
  Buffer b;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = std::max<VkDeviceSize>(size, 4);
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VK_CHECK(vkCreateBuffer(gpu.device, &info, nullptr, &b.buffer));
  const VkDevice device = gpu.device;
  const VkBuffer buffer = b.buffer;
  cleanup.add([=] { vkDestroyBuffer(device, buffer, nullptr); });
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(gpu.device, b.buffer, &req);
  // HOST_CACHED preferred: the read-back buffers are read by the CPU.
  const VkDeviceMemory memory = allocate(gpu, req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                         VK_MEMORY_PROPERTY_HOST_CACHED_BIT, cleanup);
  VK_CHECK(vkBindBufferMemory(gpu.device, b.buffer, memory, 0));
  VK_CHECK(vkMapMemory(gpu.device, memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));  // unmapped by vkFreeMemory
  return b;
}

Attachment createAttachment(const Gpu& gpu, VkFormat format, std::uint32_t width, std::uint32_t height, Cleanup& cleanup) {
  const bool depth = format == VK_FORMAT_D32_SFLOAT;
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_TRANSFER_SRC_BIT |
      (depth ? VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT : VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT);
  VkFormatProperties props;
  vkGetPhysicalDeviceFormatProperties(gpu.physical, format, &props);
  if ((props.optimalTilingFeatures & need) != need) {
    fail(gpu.name + " cannot render to format " + std::to_string(int(format)) + " and copy it (VkFormat)");
  }
  Attachment a{format};
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
               (depth ? VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VK_CHECK(vkCreateImage(gpu.device, &info, nullptr, &a.image));
  const VkDevice device = gpu.device;
  const VkImage image = a.image;
  cleanup.add([=] { vkDestroyImage(device, image, nullptr); });
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(gpu.device, a.image, &req);
  VK_CHECK(vkBindImageMemory(gpu.device, a.image, allocate(gpu, req, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, cleanup), 0));
  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = a.image;
  view.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view.format = format;
  view.subresourceRange = {VkImageAspectFlags(depth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT), 0, 1, 0, 1};
  VK_CHECK(vkCreateImageView(gpu.device, &view, nullptr, &a.view));
  const VkImageView v = a.view;
  cleanup.add([=] { vkDestroyImageView(device, v, nullptr); });
  return a;
}

}  // namespace tessera_vk
