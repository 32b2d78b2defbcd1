// vk_pipeline.h — the export's GLSL 450 shaders as SPIR-V, the render pass,
// and one graphics pipeline per program: the fixed-function state of
// uniforms.json's raster, the vertex layout of its geometry, the y flip.
//
// Inputs: runner::Export (its raster state and image size), a runner::Program.
// Does not: record or submit commands (tessera_vk.cpp).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

#include "common/export.h"
#include "vk_device.h"

namespace tessera_vk {

// One subpass writing colour (location 0), IDs (location 1, when there is a
// second colour attachment) and depth (D32_SFLOAT); cleared on load, left in
// TRANSFER_SRC_OPTIMAL for the copies back.
VkRenderPass createRenderPass(const Gpu& gpu, const std::vector<Attachment>& color, Cleanup& cleanup);

// The program's shaders (compiled here; without gpu.primitiveIds the
// fragment shader's ID output is dropped) with the export's raster state.
VkPipeline createPipeline(const Gpu& gpu, const runner::Export& x, const runner::Program& p, VkRenderPass pass,
                          VkPipelineLayout layout, std::uint32_t colorAttachments, Cleanup& cleanup);

}  // namespace tessera_vk
