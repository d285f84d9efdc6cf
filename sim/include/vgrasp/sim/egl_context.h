// An off-screen OpenGL context through EGL, with no display: Mesa's surfaceless platform (CPU
// llvmpipe) or, where present, an EGL device (e.g. NVIDIA). RAII: the context is made current on
// construction and destroyed with the object.
#pragma once

#include <string>

namespace vgrasp::sim {

class EglContext {
 public:
  EglContext();  // throws vgrasp::Error with EGL's error code if no context can be made
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void make_current() const;
  const std::string& renderer() const { return renderer_; }  // GL_RENDERER, e.g. "llvmpipe ..."

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string renderer_;
};

}  // namespace vgrasp::sim
