#include "render/device.h"

#include <fmt/format.h>

#include "core/error.h"

namespace faceanim::render {

Device& Device::get() {
  static Device device;
  return device;
}

void Device::check(const char* what) {
  std::string message;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    message.swap(errors_);
  }
  if (!message.empty()) {
    throw core::InternalError(fmt::format("Embree failed while {}: {}", what, message));
  }
}

Device::Device() {
  device_ = rtcNewDevice(nullptr);
  if (device_ == nullptr) {
    throw core::InternalError(fmt::format("cannot create the Embree device (error {})",
                                          static_cast<int>(rtcGetDeviceError(nullptr))));
  }
  rtcSetDeviceErrorFunction(device_, &Device::onError, this);
}

Device::~Device() { rtcReleaseDevice(device_); }

void Device::onError(void* self, RTCError code, const char* text) {
  auto* d = static_cast<Device*>(self);
  std::lock_guard<std::mutex> lock(d->mutex_);
  if (!d->errors_.empty()) d->errors_ += "; ";
  d->errors_ += fmt::format("error {}: {}", static_cast<int>(code), text ? text : "");
}

}  // namespace faceanim::render
