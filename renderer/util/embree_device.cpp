#include "renderer/util/embree_device.h"

#include <fmt/format.h>

namespace tessera {
namespace {

void keepFirstError(void* userPtr, RTCError code, const char* message) {
  if (code == RTC_ERROR_NONE) return;
  auto* first = static_cast<std::string*>(userPtr);
  if (first->empty())
    *first = fmt::format("Embree error {}: {}", static_cast<int>(code),
                         message ? message : "(no message)");
}

}  // namespace

EmbreeDevice::EmbreeDevice() : device_(rtcNewDevice(nullptr)) {
  if (device_) rtcSetDeviceErrorFunction(device_, keepFirstError, &firstError_);
}

EmbreeDevice::~EmbreeDevice() {
  if (device_) rtcReleaseDevice(device_);
}

std::string EmbreeDevice::takeError() {
  std::string error;
  error.swap(firstError_);
  if (device_) {
    const RTCError code = rtcGetDeviceError(device_);
    if (error.empty() && code != RTC_ERROR_NONE)
      error = fmt::format("Embree error {}", static_cast<int>(code));
  }
  return error;
}

}  // namespace tessera
