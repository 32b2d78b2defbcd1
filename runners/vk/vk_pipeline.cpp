// vk_pipeline.cpp — GLSL to SPIR-V, the render pass and the graphics
// pipelines (vk_pipeline.h). "Spec": the Vulkan 1.3 specification.
#include "vk_pipeline.h"

#include <glslang/Include/glslang_c_interface.h>
#include <glslang/Public/resource_limits_c.h>

#include <cstdio>
#include <sstream>
#include <string>

namespace tessera_vk {

namespace {

// GLSL 450 to SPIR-V, in-process, with glslang's C interface (the reference
// compiler; Debian 12's libshaderc.so leaves glslang's symbols undefined).
// Needs glslang_initialize_process() first. Without the geometryShader
// feature the fragment shader's ID output is cut out: gl_PrimitiveID in a
// fragment shader needs the Geometry SPIR-V capability (Spec, appendix
// "SPIR-V Environment"), i.e. that feature.
std::vector<std::uint32_t> compileGlsl(const runner::Shader& shader, glslang_stage_t stage, bool dropPrimitiveId) {
  std::string source = shader.source;
  if (dropPrimitiveId) {
    // The export's form: "layout(location = 1) out uint primitiveId;" and one
    // statement using gl_PrimitiveID. Drop both lines.
    std::istringstream in(source);
    std::string line, kept;
    while (std::getline(in, line)) {
      if (line.find("gl_PrimitiveID") == std::string::npos && line.find("out uint primitiveId") == std::string::npos) {
        kept += line + "\n";
      }
    }
    source = kept;
  }
  const auto messages = glslang_messages_t(GLSLANG_MSG_SPV_RULES_BIT | GLSLANG_MSG_VULKAN_RULES_BIT);
  glslang_input_t input{};
  input.language = GLSLANG_SOURCE_GLSL;
  input.stage = stage;
  input.client = GLSLANG_CLIENT_VULKAN;
  input.client_version = GLSLANG_TARGET_VULKAN_1_1;
  input.target_language = GLSLANG_TARGET_SPV;
  input.target_language_version = GLSLANG_TARGET_SPV_1_3;  // the SPIR-V of Vulkan 1.1
  input.code = source.c_str();
  input.default_version = 450;
  input.default_profile = GLSLANG_NO_PROFILE;
  input.messages = messages;
  input.resource = glslang_default_resource();
  glslang_shader_t* compiled = glslang_shader_create(&input);
  glslang_program_t* program = glslang_program_create();
  std::string log;
  bool ok = glslang_shader_preprocess(compiled, &input) && glslang_shader_parse(compiled, &input);
  if (!ok) log = glslang_shader_get_info_log(compiled);
  if (ok) {
    glslang_program_add_shader(program, compiled);
    ok = glslang_program_link(program, messages);
    if (!ok) log = glslang_program_get_info_log(program);
  }
  std::vector<std::uint32_t> spirv;
  if (ok) {
    glslang_program_SPIRV_generate(program, stage);
    spirv.resize(glslang_program_SPIRV_get_size(program));  // in 32-bit words
    glslang_program_SPIRV_get(program, spirv.data());
    if (const char* m = glslang_program_SPIRV_get_messages(program); m && *m) {
      std::fprintf(stderr, "%s: %s", shader.file.c_str(), m);
    }
  }
  glslang_program_delete(program);
  glslang_shader_delete(compiled);
  if (!ok || spirv.empty()) runner::fail(shader.file.string() + ": GLSL to SPIR-V failed:\n" + log);
  return spirv;
}

VkShaderModule shaderModule(const Gpu& gpu, const std::vector<std::uint32_t>& spirv, Cleanup& cleanup) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = spirv.size() * 4;
  info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(gpu.device, &info, nullptr, &module));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyShaderModule(device, module, nullptr); });
  return module;
}

VkCullModeFlags cullMode(runner::Cull c) {
  return c == runner::Cull::back ? VK_CULL_MODE_BACK_BIT : c == runner::Cull::front ? VK_CULL_MODE_FRONT_BIT
                                                                                    : VK_CULL_MODE_NONE;
}

// float32 x 1..4 components.
VkFormat attributeFormat(std::uint32_t components) {
  const VkFormat formats[] = {VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32G32_SFLOAT, VK_FORMAT_R32G32B32_SFLOAT,
                              VK_FORMAT_R32G32B32A32_SFLOAT};
  return formats[components - 1];
}

}  // namespace

VkRenderPass createRenderPass(const Gpu& gpu, const std::vector<Attachment>& color, Cleanup& cleanup) {
  std::vector<VkAttachmentDescription> descriptions;
  std::vector<VkAttachmentReference> colorRefs;
  for (const Attachment& a : color) {
    colorRefs.push_back({std::uint32_t(descriptions.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
    descriptions.push_back({0, a.format, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE,
                            VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                            VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
  }
  const VkAttachmentReference depthRef{std::uint32_t(descriptions.size()), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  descriptions.push_back({0, VK_FORMAT_D32_SFLOAT, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                          VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                          VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = std::uint32_t(colorRefs.size());
  subpass.pColorAttachments = colorRefs.data();
  subpass.pDepthStencilAttachment = &depthRef;
  // The attachment writes (and the final layout transitions) happen before the
  // copies read the images (Spec, "Render Pass Creation", VkSubpassDependency).
  VkSubpassDependency after{};
  after.srcSubpass = 0;
  after.dstSubpass = VK_SUBPASS_EXTERNAL;
  after.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  after.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  after.dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  after.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = std::uint32_t(descriptions.size());
  info.pAttachments = descriptions.data();
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = 1;
  info.pDependencies = &after;
  VkRenderPass pass = VK_NULL_HANDLE;
  VK_CHECK(vkCreateRenderPass(gpu.device, &info, nullptr, &pass));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyRenderPass(device, pass, nullptr); });
  return pass;
}

VkPipeline createPipeline(const Gpu& gpu, const runner::Export& x, const runner::Program& p, VkRenderPass pass,
                          VkPipelineLayout layout, std::uint32_t colorAttachments, Cleanup& cleanup) {
  const bool drop = !gpu.primitiveIds;
  const VkShaderModule vs = shaderModule(gpu, compileGlsl(p.vertex, GLSLANG_STAGE_VERTEX, false), cleanup);
  const VkShaderModule fs = shaderModule(gpu, compileGlsl(p.fragment, GLSLANG_STAGE_FRAGMENT, drop), cleanup);
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vs;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fs;
  stages[1].pName = "main";

  // One interleaved vertex buffer at binding 0; attributes at their locations.
  const runner::Geometry& g = p.geometry;
  const VkVertexInputBindingDescription binding{0, g.stride, VK_VERTEX_INPUT_RATE_VERTEX};
  std::vector<VkVertexInputAttributeDescription> attributes;
  for (const runner::Attribute& a : g.attributes) {
    attributes.push_back({a.location, 0, attributeFormat(a.components), a.offset});
  }
  VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertexInput.vertexBindingDescriptionCount = 1;
  vertexInput.pVertexBindingDescriptions = &binding;
  vertexInput.vertexAttributeDescriptionCount = std::uint32_t(attributes.size());
  vertexInput.pVertexAttributeDescriptions = attributes.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

  // The y flip: a viewport of height -H at y = H maps NDC y = +1 (up) to
  // framebuffer row 0, the top row of the image files (Spec, "Controlling the
  // Viewport": y_f = (p_y / 2) y_d + o_y, here p_y = -H, o_y = H / 2). Rows then
  // come back top to bottom: no flip when reading back. The mirror also flips
  // the sign of the area that decides a triangle's facing (Spec, "Basic
  // Polygon Rasterization"), so the scene's counter-clockwise front faces are
  // VK_FRONT_FACE_COUNTER_CLOCKWISE, as in OpenGL (checked: culling matches).
  const VkViewport viewport{0.0f, float(x.height), float(x.width), -float(x.height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {x.width, x.height}};
  VkPipelineViewportStateCreateInfo viewportState{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewportState.viewportCount = 1;
  viewportState.pViewports = &viewport;
  viewportState.scissorCount = 1;
  viewportState.pScissors = &scissor;

  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = cullMode(x.raster.cull);
  raster.frontFace = x.raster.frontFace == runner::FrontFace::ccw ? VK_FRONT_FACE_COUNTER_CLOCKWISE : VK_FRONT_FACE_CLOCKWISE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  // Depth writes happen only with the test enabled (Spec, "Depth Test"), as in Tessera.
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = x.raster.depthTest;
  depth.depthWriteEnable = x.raster.depthWrite;
  depth.depthCompareOp = VkCompareOp(x.raster.depthFunc);  // runner::CompareOp has VkCompareOp's order
  // No blending: each fragment replaces the pixel, as in Tessera.
  std::vector<VkPipelineColorBlendAttachmentState> blend(colorAttachments);
  for (auto& b : blend) {
    b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  }
  VkPipelineColorBlendStateCreateInfo blendState{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blendState.attachmentCount = colorAttachments;
  blendState.pAttachments = blend.data();

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vertexInput;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewportState;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blendState;
  info.layout = layout;
  info.renderPass = pass;
  info.subpass = 0;
  VkPipeline pipeline = VK_NULL_HANDLE;
  const VkResult r = vkCreateGraphicsPipelines(gpu.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
  check(r, ("vkCreateGraphicsPipelines (program " + p.name + ")").c_str());
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyPipeline(device, pipeline, nullptr); });
  return pipeline;
}

}  // namespace tessera_vk
