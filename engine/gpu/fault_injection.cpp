#include "engine/gpu/fault_injection.h"

#include <atomic>
#include <charconv>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include "relume/error.h"

namespace relume::gpu {

namespace {

struct Plan {
  FaultSite site = FaultSite::device_memory;
  VkResult result = VK_SUCCESS;
  uint64_t at = 0;  // 1-based call count at the site
};

// nullopt when unset; throws for a malformed value.
std::optional<Plan> parse(const char* text) {
  if (!text || !*text) return std::nullopt;
  const std::string_view value(text);
  auto bad = [&] {
    return Error(ErrorKind::usage, "RELUME_FAULT_INJECTION=\"" + std::string(value) +
                                       "\": expected device-memory:N, device-lost:N or timeout:N (N >= 1)");
  };
  const size_t colon = value.find(':');
  if (colon == std::string_view::npos) throw bad();
  const std::string_view kind = value.substr(0, colon), count = value.substr(colon + 1);
  Plan plan;
  if (kind == "device-memory") plan = {FaultSite::device_memory, VK_ERROR_OUT_OF_DEVICE_MEMORY, 0};
  else if (kind == "device-lost") plan = {FaultSite::submit, VK_ERROR_DEVICE_LOST, 0};
  else if (kind == "timeout") plan = {FaultSite::fence_wait, VK_TIMEOUT, 0};
  else throw bad();
  const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), plan.at);
  if (ec != std::errc() || end != count.data() + count.size() || plan.at == 0) throw bad();
  return plan;
}

const std::optional<Plan>& plan() {
  static const std::optional<Plan> p = [] {
    try {
      return parse(std::getenv("RELUME_FAULT_INJECTION"));
    } catch (const Error&) {
      return std::optional<Plan>();  // reported by check_fault_injection_setting
    }
  }();
  return p;
}

std::atomic<uint64_t> g_calls[3];

}  // namespace

VkResult injected_fault(FaultSite site) {
  const std::optional<Plan>& p = plan();
  if (!p || p->site != site) return VK_SUCCESS;
  return g_calls[size_t(site)].fetch_add(1, std::memory_order_relaxed) + 1 == p->at ? p->result : VK_SUCCESS;
}

void check_fault_injection_setting() { parse(std::getenv("RELUME_FAULT_INJECTION")); }

}  // namespace relume::gpu
