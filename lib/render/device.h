#pragma once

// The Embree device: one per process, its errors turned into exceptions, and the ray
// records handed to it.

#include <embree3/rtcore.h>

#include <glm/vec3.hpp>
#include <mutex>
#include <string>

namespace faceanim::render {

/// The geometry and instance id Embree reports for "no hit".
constexpr unsigned kInvalidId = RTC_INVALID_GEOMETRY_ID;

/// The process's one Embree device. Embree reports errors through a callback
/// (rtcSetDeviceErrorFunction, as in Embree's tutorials/minimal/minimal.cpp) on any
/// thread; they are collected and thrown as core::InternalError by check() after the
/// call that caused them (throwing through Embree's C frames would be undefined).
class Device {
 public:
  /// The device, created on first use (core::InternalError if Embree cannot make one).
  static Device& get();

  RTCDevice handle() const { return device_; }

  /// Throws core::InternalError if Embree reported an error since the last check;
  /// `what` says what was being done ("building the scene").
  void check(const char* what);

  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

 private:
  Device();
  ~Device();
  static void onError(void* self, RTCError code, const char* text);

  RTCDevice device_ = nullptr;
  std::mutex mutex_;
  std::string errors_;
};

/// An Embree ray from `origin` along `dir` (unit length) up to `tfar`: every mask bit,
/// no motion blur, `id` for matching it to its sample.
inline RTCRay makeRay(glm::vec3 origin, glm::vec3 dir, float tfar, unsigned id) {
  RTCRay r;
  r.org_x = origin.x;
  r.org_y = origin.y;
  r.org_z = origin.z;
  r.tnear = 0.0f;
  r.dir_x = dir.x;
  r.dir_y = dir.y;
  r.dir_z = dir.z;
  r.time = 0.0f;
  r.tfar = tfar;
  r.mask = 0xffffffffU;
  r.id = id;
  r.flags = 0;
  return r;
}

/// makeRay for a closest-hit query, with no hit yet.
inline RTCRayHit makeRayHit(glm::vec3 origin, glm::vec3 dir, float tfar, unsigned id) {
  RTCRayHit rh;
  rh.ray = makeRay(origin, dir, tfar, id);
  rh.hit.geomID = kInvalidId;
  rh.hit.instID[0] = kInvalidId;
  return rh;
}

/// The direction of a ray, as stored.
inline glm::vec3 rayDirection(const RTCRay& r) { return {r.dir_x, r.dir_y, r.dir_z}; }

}  // namespace faceanim::render
