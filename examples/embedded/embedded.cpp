// relume-embedded: a game that owns its Vulkan instance, device, queue, command buffers and image, and has
// Relume record the lit frame into them, as Dear ImGui's Vulkan backend does. It draws the paper's map
// into its own image a few frames in a row (two frames in flight, a light moving), reads the last one
// back, and compares it with what Relume draws on a device of its own: the pixels must be the same.
//
//   relume-embedded SEED_ASSETS [--out FILE.png]
//
// Validation: with RELUME_VALIDATION=1 the game's own instance enables VK_LAYER_KHRONOS_validation and
// counts every warning and error it reports (Relume's calls on the game's device included).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include <relume/relume.h>

namespace {

constexpr uint32_t kWidth = 320, kHeight = 240;
constexpr uint32_t kFramesInFlight = 2;
constexpr uint32_t kFrames = 6;
constexpr relume::Vec3 kLightAtTheEnd{100.0, 50.0, 80.0};

void check(VkResult r, const char* what) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string(what) + " failed: VkResult " + std::to_string(int(r)));
}

uint32_t g_messages = 0;
VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void*) {
  ++g_messages;
  std::fprintf(stderr, "relume-embedded: validation: %s\n", data->pMessage);
  return VK_FALSE;
}

// Memory of the first type that has `want`, for what `req` asks.
VkDeviceMemory allocate(VkPhysicalDevice physical, VkDevice device, const VkMemoryRequirements& req,
                        VkMemoryPropertyFlags want, const char* what) {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(physical, &props);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = props.memoryTypeCount;
  for (uint32_t i = 0; i < props.memoryTypeCount && alloc.memoryTypeIndex == props.memoryTypeCount; ++i)
    if ((req.memoryTypeBits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) alloc.memoryTypeIndex = i;
  if (alloc.memoryTypeIndex == props.memoryTypeCount) throw std::runtime_error(std::string("no memory type for ") + what);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vkAllocateMemory(device, &alloc, nullptr, &memory), what);
  return memory;
}

void barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkPipelineStageFlags2 src_stage,
             VkAccessFlags2 src_access, VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = src_stage, b.srcAccessMask = src_access;
  b.dstStageMask = dst_stage, b.dstAccessMask = dst_access;
  b.oldLayout = from, b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dep.imageMemoryBarrierCount = 1;
  dep.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &dep);
}

int run(const std::filesystem::path& seed, const std::filesystem::path& out) {
  const char* env = std::getenv("RELUME_VALIDATION");
  const bool validation = env && std::strcmp(env, "1") == 0;

  // ---- The game's own Vulkan objects.
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "relume-embedded";
  app.apiVersion = VK_API_VERSION_1_3;
  const char* layer = "VK_LAYER_KHRONOS_validation";
  const char* debug_ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = on_message;
  VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  instance_info.pApplicationInfo = &app;
  if (validation) {
    instance_info.pNext = &messenger_info;  // also reports instance creation itself
    instance_info.enabledLayerCount = 1;
    instance_info.ppEnabledLayerNames = &layer;
    instance_info.enabledExtensionCount = 1;
    instance_info.ppEnabledExtensionNames = &debug_ext;
  }
  VkInstance instance = VK_NULL_HANDLE;
  check(vkCreateInstance(&instance_info, nullptr, &instance), "vkCreateInstance");
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  if (validation) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    check(create(instance, &messenger_info, nullptr, &messenger), "vkCreateDebugUtilsMessengerEXT");
  }

  uint32_t count = 0;
  vkEnumeratePhysicalDevices(instance, &count, nullptr);
  std::vector<VkPhysicalDevice> physicals(count);
  vkEnumeratePhysicalDevices(instance, &count, physicals.data());
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  uint32_t family = 0;
  for (VkPhysicalDevice p : physicals) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(p, &props);
    if (props.apiVersion < VK_API_VERSION_1_3) continue;
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(p, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(p, &n, families.data());
    for (uint32_t f = 0; f < n && !physical; ++f)
      if (families[f].queueFlags & VK_QUEUE_GRAPHICS_BIT) physical = p, family = f;
    if (physical) break;
  }
  if (!physical) throw std::runtime_error("no Vulkan 1.3 device with a graphics queue");

  float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  features13.dynamicRendering = VK_TRUE;  // what Relume asks of a game's device
  features13.synchronization2 = VK_TRUE;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features13};
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  VkDevice device = VK_NULL_HANDLE;
  check(vkCreateDevice(physical, &device_info, nullptr, &device), "vkCreateDevice");
  VkQueue queue = VK_NULL_HANDLE;
  vkGetDeviceQueue(device, family, 0, &queue);

  // The game's render target and a buffer to read it back.
  VkImageCreateInfo image_info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  image_info.imageType = VK_IMAGE_TYPE_2D;
  image_info.format = VK_FORMAT_R8G8B8A8_UNORM;
  image_info.extent = {kWidth, kHeight, 1};
  image_info.mipLevels = image_info.arrayLayers = 1;
  image_info.samples = VK_SAMPLE_COUNT_1_BIT;
  image_info.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  VkImage image = VK_NULL_HANDLE;
  check(vkCreateImage(device, &image_info, nullptr, &image), "vkCreateImage");
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device, image, &req);
  VkDeviceMemory image_memory = allocate(physical, device, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "the image");
  check(vkBindImageMemory(device, image, image_memory, 0), "vkBindImageMemory");
  VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view_info.image = image;
  view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view_info.format = image_info.format;
  view_info.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  VkImageView view = VK_NULL_HANDLE;
  check(vkCreateImageView(device, &view_info, nullptr, &view), "vkCreateImageView");

  const VkDeviceSize bytes = VkDeviceSize(kWidth) * kHeight * 4;
  VkBufferCreateInfo buffer_info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  buffer_info.size = bytes;
  buffer_info.usage = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  VkBuffer readback = VK_NULL_HANDLE;
  check(vkCreateBuffer(device, &buffer_info, nullptr, &readback), "vkCreateBuffer");
  vkGetBufferMemoryRequirements(device, readback, &req);
  VkDeviceMemory readback_memory = allocate(
      physical, device, req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, "the readback");
  check(vkBindBufferMemory(device, readback, readback_memory, 0), "vkBindBufferMemory");

  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool_info.queueFamilyIndex = family;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(vkCreateCommandPool(device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
  VkCommandBuffer cmds[kFramesInFlight];
  VkCommandBufferAllocateInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cmd_info.commandPool = pool;
  cmd_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cmd_info.commandBufferCount = kFramesInFlight;
  check(vkAllocateCommandBuffers(device, &cmd_info, cmds), "vkAllocateCommandBuffers");
  VkFence fences[kFramesInFlight];
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  fence_info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  for (VkFence& f : fences) check(vkCreateFence(device, &fence_info, nullptr, &f), "vkCreateFence");

  // ---- Relume on the game's device.
  relume::Image embedded_image;
  std::string device_name;
  {
    relume::EmbeddedDesc desc;
    desc.instance = instance;
    desc.physical_device = physical;
    desc.device = device;
    desc.queue = queue;
    desc.queue_family = family;
    desc.color_format = image_info.format;
    desc.frames_in_flight = kFramesInFlight;
    relume::Runtime relume(desc);
    device_name = relume.device_name();
    const relume::Runtime::SceneContents map = relume.load_scene(seed / "maps/testMap.yaml");
    if (map.lights.empty()) throw std::runtime_error("the map has no lights to move");
    const relume::LightHandle moving = map.lights.front();
    for (uint32_t frame = 0; frame < kFrames; ++frame) {
      const uint32_t slot = frame % kFramesInFlight;
      check(vkWaitForFences(device, 1, &fences[slot], VK_TRUE, 10'000'000'000ull), "vkWaitForFences");
      check(vkResetFences(device, 1, &fences[slot]), "vkResetFences");
      // One of the map's lights wanders, and ends where the owned-device comparison puts it.
      const bool last = frame + 1 == kFrames;
      relume.set_light_position(moving, last ? kLightAtTheEnd : relume::Vec3{40.0 * frame, 0, 60});
      VkCommandBuffer cmd = cmds[slot];
      check(vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
      VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
      check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
      // The previous frame's copy read the image: its contents are replaced, so UNDEFINED is fine.
      barrier(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
              VK_PIPELINE_STAGE_2_COPY_BIT, 0, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
      relume.record(cmd, {image, view, {kWidth, kHeight}}, slot);
      if (last) {
        barrier(cmd, image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {kWidth, kHeight, 1};
        vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback, 1, &region);
      }
      check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
      VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
      submit.commandBufferCount = 1;
      submit.pCommandBuffers = &cmd;
      check(vkQueueSubmit(queue, 1, &submit, fences[slot]), "vkQueueSubmit");
    }
    check(vkDeviceWaitIdle(device), "vkDeviceWaitIdle");  // before Relume frees what the frames used
  }
  void* mapped = nullptr;
  check(vkMapMemory(device, readback_memory, 0, bytes, 0, &mapped), "vkMapMemory");
  embedded_image.width = kWidth, embedded_image.height = kHeight;
  embedded_image.rgba.assign(static_cast<const uint8_t*>(mapped), static_cast<const uint8_t*>(mapped) + bytes);
  vkUnmapMemory(device, readback_memory);

  // ---- The game's teardown: Relume is gone, every object here is the game's own.
  for (VkFence f : fences) vkDestroyFence(device, f, nullptr);
  vkDestroyCommandPool(device, pool, nullptr);
  vkDestroyBuffer(device, readback, nullptr);
  vkFreeMemory(device, readback_memory, nullptr);
  vkDestroyImageView(device, view, nullptr);
  vkDestroyImage(device, image, nullptr);
  vkFreeMemory(device, image_memory, nullptr);
  vkDestroyDevice(device, nullptr);
  if (messenger) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    destroy(instance, messenger, nullptr);
  }
  vkDestroyInstance(instance, nullptr);

  // ---- The same frame on a device Relume owns.
  relume::RuntimeDesc owned_desc;
  owned_desc.title = "relume-embedded (owned)";
  owned_desc.width = kWidth, owned_desc.height = kHeight;
  owned_desc.headless = true;
  relume::Runtime owned(owned_desc);
  const relume::Runtime::SceneContents map = owned.load_scene(seed / "maps/testMap.yaml");
  owned.set_light_position(map.lights.front(), kLightAtTheEnd);
  owned.draw();
  const relume::Image owned_image = owned.read_image();
  const uint32_t owned_messages = owned.validation_messages();

  size_t differing = 0;
  int max_diff = 0;
  for (size_t i = 0; i < bytes; ++i) {
    const int d = std::abs(int(embedded_image.rgba[i]) - int(owned_image.rgba[i]));
    if (d) ++differing, max_diff = std::max(max_diff, d);
  }
  if (!out.empty()) relume::write_png(out, embedded_image);
  const uint32_t messages = g_messages + owned_messages;
  if (differing)
    std::printf("relume-embedded: %ux%u drawn into the game's image on %s differs from the owned-device image in "
                "%zu bytes (max %d); %u validation messages\n",
                kWidth, kHeight, device_name.c_str(), differing, max_diff, messages);
  else
    std::printf("relume-embedded: %ux%u drawn into the game's image on %s over %u frames (%u in flight): "
                "identical to the owned-device image; %u validation messages%s\n",
                kWidth, kHeight, device_name.c_str(), kFrames, kFramesInFlight, messages,
                validation ? "" : " (validation off: RELUME_VALIDATION=1 turns it on)");
  return differing == 0 && messages == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path seed, out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (seed.empty() && !a.empty() && a[0] != '-') seed = a;
    else {
      std::fprintf(stderr, "usage: relume-embedded SEED_ASSETS [--out FILE.png]\n");
      return 2;
    }
  }
  if (seed.empty()) {
    std::fprintf(stderr, "usage: relume-embedded SEED_ASSETS [--out FILE.png]\n");
    return 2;
  }
  try {
    return run(seed, out);
  } catch (const relume::Error& e) {
    std::fprintf(stderr, "relume-embedded: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "relume-embedded: %s\n", e.what());
    return 1;
  }
}
