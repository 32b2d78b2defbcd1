// tessera_vk.cpp — tessera-vk: draws a `tessera glsl` export with Vulkan,
// offscreen, so that `tessera diff` can compare it with `tessera render`.
//
// Inputs: the export as runner::openExport reads it (the 450 shaders, their
// TesseraDraw uniform block, object<i>.bin); a device from vk_device.cpp,
// pipelines from vk_pipeline.cpp.
// Does not: parse the command line, read files or write images
// (runners/common/ does, for every runner).
//
//   tessera-vk SCENE.json|EXPORT_DIR -o OUT [--depth F] [--primitive-ids F]
//              [--device N] [--list-devices] [--size WxH]
//
// In the order of this file: the std140 uniform block (and the depth-range
// premultiply), the render (attachments, descriptors, one command buffer,
// copies back), main. "Spec": the Vulkan 1.3 specification.
#include <glslang/Include/glslang_c_interface.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <vector>

#include "common/export.h"
#include "common/image_files.h"
#include "common/runner.h"
#include "vk_device.h"
#include "vk_pipeline.h"

namespace tessera_vk {

namespace {

using runner::fail;

// Vulkan's clip volume is 0 <= z <= w (Spec, "Primitive Clipping"; window
// depth z_ndc with the default minDepth 0, maxDepth 1), OpenGL's -w <= z <= w
// with window depth z_ndc / 2 + 1/2. For an OpenGL-range export we premultiply
// clipFromModel by
//     | 1 0  0   0  |
//     | 0 1  0   0  |     z' = (z + w) / 2, so z'/w = z_ndc / 2 + 1/2:
//     | 0 0 1/2 1/2 |     the same window depth and the same clip volume.
//     | 0 0  0   1  |
// (Column-major: element 4c + 2 of column c.) The product is rounded to float
// here, and the GPU then divides and interpolates z' instead of OpenGL's
// z/2 + 1/2 after the divide, so depth differs from Tessera's (and OpenGL's) by
// rounding (a few ulps), enough to flip some exact depth ties; to avoid it,
// render the scene with the camera's "clip_depth": "zero_to_one".
void openGlToVulkanDepth(std::vector<float>& clipFromModel) {
  for (int c = 0; c < 4; ++c) {
    clipFromModel[4 * c + 2] = 0.5f * clipFromModel[4 * c + 2] + 0.5f * clipFromModel[4 * c + 3];
  }
}

// The bytes of the program's TesseraDraw block: its `uniforms` at the offsets
// of `uniform_block_450.members` (std140, GLSL 4.50 / OpenGL 4.5 section
// 7.6.2.2): element e of an array at offset + e * array_stride; column c of a
// matrix a further 16 * c bytes in (std140 pads matrix columns to vec4).
std::vector<unsigned char> uniformBlock(const runner::Program& p, const runner::Node& program, bool openGlDepthRange) {
  const runner::Node block = program["uniform_block_450"];
  if (block["layout"].str() != "std140") block["layout"].bad("expected \"std140\"");
  if (block["set"].u32() != 0 || block["binding"].u32() != 0) block.bad("expected set 0, binding 0");
  std::vector<unsigned char> bytes(block["size"].u32(), 0);
  const runner::Node members = block["members"];
  bool adjusted = false;  // clipFromModel premultiplied for Vulkan's depth range
  for (std::size_t m = 0; m < members.size(); ++m) {
    const runner::Node member = members[m];
    const std::string name = member["name"].str();
    const runner::Uniform& uniform = p.uniform(name);
    const runner::GlslType type = uniform.type;
    const std::uint32_t elements = std::max<std::uint32_t>(uniform.array, 1);
    const std::uint32_t offset = member["offset"].u32(), stride = member["array_stride"].u32();
    if (uniform.array > 0 && stride == 0) member["array_stride"].bad("0 for an array");
    std::vector<std::uint32_t> words = uniform.words;
    if (name == "clipFromModel" && openGlDepthRange) {
      std::vector<float> m4 = runner::clipFromModel(p).floats();
      openGlToVulkanDepth(m4);
      std::memcpy(words.data(), m4.data(), 64);
      adjusted = true;
    }
    const std::uint64_t extent = std::uint64_t(elements - 1) * stride + (type.columns - 1) * 16u + type.rows * 4u;
    if (extent > member["size"].u32() || offset + extent > bytes.size()) {
      member.bad("does not fit its size or the block's");
    }
    std::size_t next = 0;  // index into words
    for (std::uint32_t e = 0; e < elements; ++e) {
      for (int c = 0; c < type.columns; ++c) {
        for (int r = 0; r < type.rows; ++r, ++next) {
          unsigned char* at = bytes.data() + offset + std::size_t(e) * stride + c * 16u + r * 4u;
          std::memcpy(at, &words[next], 4);  // little-endian host assumed, as the .bin files are
        }
      }
    }
  }
  if (openGlDepthRange && !adjusted) members.bad("no clipFromModel to adjust for Vulkan's depth range");
  return bytes;
}

runner::Frame render(const Gpu& gpu, const runner::Export& x, const std::vector<std::vector<unsigned char>>& blocks,
                     Cleanup& cleanup) {
  const VkDevice device = gpu.device;
  const std::uint32_t w = x.width, h = x.height;
  const VkDeviceSize pixels = VkDeviceSize(w) * h;

  // Attachments: colour, IDs (if the device can), depth.
  std::vector<Attachment> color = {createAttachment(gpu, VK_FORMAT_R32G32B32A32_SFLOAT, w, h, cleanup)};
  if (gpu.primitiveIds) color.push_back(createAttachment(gpu, VK_FORMAT_R32_UINT, w, h, cleanup));
  const Attachment depth = createAttachment(gpu, VK_FORMAT_D32_SFLOAT, w, h, cleanup);
  const VkRenderPass pass = createRenderPass(gpu, color, cleanup);
  std::vector<VkImageView> views;
  for (const Attachment& a : color) views.push_back(a.view);
  views.push_back(depth.view);
  VkFramebufferCreateInfo fbInfo{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fbInfo.renderPass = pass;
  fbInfo.attachmentCount = std::uint32_t(views.size());
  fbInfo.pAttachments = views.data();
  fbInfo.width = w;
  fbInfo.height = h;
  fbInfo.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFramebuffer(device, &fbInfo, nullptr, &framebuffer));
  cleanup.add([=] { vkDestroyFramebuffer(device, framebuffer, nullptr); });

  // The uniform block at set 0, binding 0, seen by both stages.
  VkDescriptorSetLayoutBinding uboBinding{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
                                          VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.bindingCount = 1;
  setInfo.pBindings = &uboBinding;
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout));
  cleanup.add([=] { vkDestroyDescriptorSetLayout(device, setLayout, nullptr); });
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout));
  cleanup.add([=] { vkDestroyPipelineLayout(device, layout, nullptr); });
  const std::uint32_t programs = std::uint32_t(std::max<std::size_t>(x.programs.size(), 1));
  VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, programs};
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.maxSets = programs;
  poolInfo.poolSizeCount = 1;
  poolInfo.pPoolSizes = &poolSize;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &pool));
  cleanup.add([=] { vkDestroyDescriptorPool(device, pool, nullptr); });

  // Per program: its pipeline, geometry buffer, uniform buffer and descriptor set.
  struct Draw {
    VkPipeline pipeline;
    VkBuffer geometry;
    VkDescriptorSet set;
  };
  std::vector<Draw> draws;
  for (std::size_t i = 0; i < x.programs.size(); ++i) {
    const runner::Program& p = x.programs[i];
    Draw d{};
    d.pipeline = createPipeline(gpu, x, p, pass, layout, std::uint32_t(color.size()), cleanup);
    // The .bin as one buffer: the vertex view and the index view are offsets in it.
    const std::vector<unsigned char>& bin = p.geometry.bytes;
    const Buffer geometry = createBuffer(gpu, bin.size(), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                                         cleanup);
    std::memcpy(geometry.mapped, bin.data(), bin.size());
    d.geometry = geometry.buffer;
    const Buffer ubo = createBuffer(gpu, blocks[i].size(), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, cleanup);
    std::memcpy(ubo.mapped, blocks[i].data(), blocks[i].size());
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &setLayout;
    VK_CHECK(vkAllocateDescriptorSets(device, &alloc, &d.set));  // freed with the pool
    const VkDescriptorBufferInfo bufferInfo{ubo.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = d.set;
    write.dstBinding = 0;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    write.pBufferInfo = &bufferInfo;
    vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
    draws.push_back(d);
  }

  // Host buffers for the copies back: RGBA32F, R32UI and D32 are 16, 4, 4 bytes a texel.
  const Buffer colorOut = createBuffer(gpu, pixels * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT, cleanup);
  const Buffer idsOut = createBuffer(gpu, pixels * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, cleanup);
  const Buffer depthOut = createBuffer(gpu, pixels * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, cleanup);

  VkCommandPoolCreateInfo cpInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  cpInfo.queueFamilyIndex = gpu.queueFamily;
  VkCommandPool commandPool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateCommandPool(device, &cpInfo, nullptr, &commandPool));
  cleanup.add([=] { vkDestroyCommandPool(device, commandPool, nullptr); });
  VkCommandBufferAllocateInfo cbInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cbInfo.commandPool = commandPool;
  cbInfo.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cbInfo.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateCommandBuffers(device, &cbInfo, &cmd));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &begin));

  // Clear to uniforms.json's `clear`: colour, "no primitive" ID, depth.
  std::vector<VkClearValue> clears(views.size());
  std::memcpy(clears[0].color.float32, x.clear.color, sizeof x.clear.color);
  if (gpu.primitiveIds) clears[1].color.uint32[0] = x.clear.primitiveId;
  clears.back().depthStencil = {x.clear.depth, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = pass;
  rp.framebuffer = framebuffer;
  rp.renderArea = {{0, 0}, {w, h}};
  rp.clearValueCount = std::uint32_t(clears.size());
  rp.pClearValues = clears.data();
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  // The programs in order, as Tessera draws the objects (the order decides depth ties).
  for (std::size_t i = 0; i < draws.size(); ++i) {
    const runner::Geometry& g = x.programs[i].geometry;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draws[i].pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &draws[i].set, 0, nullptr);
    const VkDeviceSize vertexOffset = g.vertexOffset;
    vkCmdBindVertexBuffers(cmd, 0, 1, &draws[i].geometry, &vertexOffset);
    if (g.indexed) {
      vkCmdBindIndexBuffer(cmd, draws[i].geometry, g.indexOffset, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, g.count, 1, 0, 0, 0);
    } else {
      vkCmdDraw(cmd, g.count, 1, 0, 0);
    }
  }
  vkCmdEndRenderPass(cmd);

  // Copy each attachment (now TRANSFER_SRC_OPTIMAL) into its host buffer, row 0 first.
  auto copy = [&](const Attachment& a, const Buffer& to) {
    VkBufferImageCopy region{};
    region.imageSubresource = {VkImageAspectFlags(a.format == VK_FORMAT_D32_SFLOAT ? VK_IMAGE_ASPECT_DEPTH_BIT
                                                                                  : VK_IMAGE_ASPECT_COLOR_BIT), 0, 0, 1};
    region.imageExtent = {w, h, 1};  // bufferRowLength 0: rows tightly packed
    vkCmdCopyImageToBuffer(cmd, a.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, to.buffer, 1, &region);
  };
  copy(color[0], colorOut);
  if (gpu.primitiveIds) copy(color[1], idsOut);
  copy(depth, depthOut);
  // The copies' writes made available to the host (Spec, "Memory Dependencies";
  // the fence wait below then orders our reads after them).
  VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  toHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0, nullptr, 0,
                       nullptr);
  VK_CHECK(vkEndCommandBuffer(cmd));

  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFence(device, &fenceInfo, nullptr, &fence));
  cleanup.add([=] { vkDestroyFence(device, fence, nullptr); });
  cleanup.add([=] { vkDeviceWaitIdle(device); });  // runs first: nothing is destroyed while in use
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VK_CHECK(vkQueueSubmit(gpu.queue, 1, &submit, fence));
  VK_CHECK(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX));

  // Rows come back top to bottom (the flipped viewport): no flip here.
  runner::Frame f;
  f.width = w;
  f.height = h;
  const auto* c = static_cast<const float*>(colorOut.mapped);
  f.rgba.assign(c, c + pixels * 4);
  const auto* z = static_cast<const float*>(depthOut.mapped);
  f.depth.assign(z, z + pixels);
  if (gpu.primitiveIds) {
    const auto* id = static_cast<const std::uint32_t*>(idsOut.mapped);
    f.ids.assign(id, id + pixels);
  }
  return f;
}

runner::Frame drawExport(const runner::Options& o, const runner::Export& x) {
  Cleanup cleanup;  // declared first: destroyed last, after everything below
  const VkInstance instance = createInstance(cleanup);
  const Gpu gpu = openDevice(instance, o.device.value_or(0), cleanup);
  std::fprintf(stderr, "tessera-vk: %s\n", gpu.description.c_str());
  if (!gpu.primitiveIds) {
    if (!o.ids.empty()) {
      fail("--primitive-ids: " + gpu.name + " lacks the geometryShader feature that gl_PrimitiveID in a fragment "
           "shader needs; no primitive IDs on this device (see --list-devices)");
    }
    std::fprintf(stderr, "tessera-vk: %s lacks geometryShader: the primitive-ID output is dropped\n", gpu.name.c_str());
  }
  std::vector<std::vector<unsigned char>> blocks;
  for (std::size_t i = 0; i < x.programs.size(); ++i) {
    blocks.push_back(uniformBlock(x.programs[i], x.programNode(i), x.raster.clipDepth == runner::ClipDepth::negative_one_to_one));
  }
  glslang_initialize_process();  // once, before compiling (glslang's global tables)
  struct Finalize {
    ~Finalize() { glslang_finalize_process(); }
  } finalize;
  return render(gpu, x, blocks, cleanup);
}

}  // namespace

}  // namespace tessera_vk

int main(int argc, char** argv) {
  const runner::Runner vk = {
      .name = "tessera-vk",
      .glsl = "450",
      .summary = "Draws a `tessera glsl` export (of SCENE.json, or EXPORT_DIR) with Vulkan 1.1, offscreen.\n",
      .device = "the physical device to use (default 0; see --list-devices)",
      .list = "list the Vulkan devices and exit",
      .noDevice = "no Vulkan 1.1 device with a graphics queue",
      .flags = {},
      .listDevices = tessera_vk::listDevices,
      .draw = tessera_vk::drawExport,
  };
  return runner::runnerMain(argc, argv, vk);
}
