// vk_device.h — the Vulkan objects tessera-vk draws with: instance,
// physical and logical device, memory, buffers, render-target images, and
// a Cleanup that destroys them all in reverse order.
//
// Inputs: --device N (default 0), as vkEnumeratePhysicalDevices orders them.
// Does not: compile shaders or record commands (vk_pipeline.h, tessera_vk.cpp).
// "Spec" below is the Vulkan 1.3 specification (registry.khronos.org/vulkan),
// cited by section title.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace tessera_vk {

// Calls that return a VkResult: anything but VK_SUCCESS is an error here,
// named by the call and the result.
void check(VkResult r, const char* call);
#define VK_CHECK(call) check((call), #call)

// Each object's destroy call is pushed here as it is created; they run in the
// reverse order when the Cleanup goes away, on success and on an error alike.
class Cleanup {
 public:
  Cleanup() = default;
  Cleanup(const Cleanup&) = delete;
  Cleanup& operator=(const Cleanup&) = delete;
  void add(std::function<void()> step) { steps_.push_back(std::move(step)); }
  ~Cleanup() {
    for (auto it = steps_.rbegin(); it != steps_.rend(); ++it) (*it)();
  }

 private:
  std::vector<std::function<void()>> steps_;
};

// Vulkan 1.1, no layers, no extensions (offscreen: no surface).
// runner::NoDevice (exit status 3) when there is no driver.
VkInstance createInstance(Cleanup& cleanup);

// --list-devices: index, deviceName, type and Vulkan version of each.
void listDevices();

// Everything the drawing needs about the device.
struct Gpu {
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queueFamily = 0;
  VkPhysicalDeviceMemoryProperties memory{};
  bool primitiveIds = false;  // the geometryShader feature is there and enabled
  std::string name;           // deviceName
  std::string description;    // "device N: NAME (TYPE, Vulkan X.Y.Z)"
};

// Device `index`, with one graphics queue and geometryShader when it has it.
// runner::NoDevice when there is none, or it lacks Vulkan 1.1 or a graphics queue.
Gpu openDevice(VkInstance instance, std::uint32_t index, Cleanup& cleanup);

// A buffer in host-visible, coherent memory, mapped for its whole life
// (simple, and on lavapipe all memory is host memory anyway; a discrete GPU
// would rather copy vertex data into device-local memory).
struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  void* mapped = nullptr;
};
Buffer createBuffer(const Gpu& gpu, VkDeviceSize size, VkBufferUsageFlags usage, Cleanup& cleanup);

// A 2D render target in device-local memory that can be copied from:
// a colour format, or VK_FORMAT_D32_SFLOAT for depth.
struct Attachment {
  VkFormat format;
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};
Attachment createAttachment(const Gpu& gpu, VkFormat format, std::uint32_t width, std::uint32_t height, Cleanup& cleanup);

}  // namespace tessera_vk
