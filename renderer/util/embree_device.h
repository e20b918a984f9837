#pragma once
// An Embree device with its error callback set right after it is made, as Embree's
// tutorials/minimal does. Embree must not unwind through the callback, so the first message is
// kept and the owner throws its own error after the call that failed. Used by the frame's scene
// (renderer/embree_scene.cpp) and the radiosity patch scene.
#include <embree3/rtcore.h>

#include <string>

namespace tessera {

class EmbreeDevice {
 public:
  EmbreeDevice();  // check with bool: Embree may fail to make a device
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  explicit operator bool() const { return device_ != nullptr; }
  RTCDevice get() const { return device_; }
  // The first error reported since the last call (the callback's message, or the device's
  // error code), and clears it; empty when there was none.
  std::string takeError();

 private:
  RTCDevice device_ = nullptr;
  std::string firstError_;
};

}  // namespace tessera
