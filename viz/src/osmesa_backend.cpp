#include "osmesa_backend.h"

#include <GL/osmesa.h>

#include <vector>

namespace viewaware::viz::internal {

struct OsmesaHandle {
  OSMesaContext context = nullptr;
  // OSMesa needs a colour buffer to make a context current; we render into our own
  // framebuffer object, so this one stays small.
  std::vector<unsigned char> buffer = std::vector<unsigned char>(16 * 16 * 4, 0);
};

OsmesaHandle* OsmesaCreate(std::string* why) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            24,
                            OSMESA_STENCIL_BITS,
                            8,
                            OSMESA_PROFILE,
                            OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            3,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            3,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (context == nullptr) {
    if (why) *why = "osmesa: OSMesaCreateContextAttribs failed (GL 3.3 core)";
    return nullptr;
  }
  auto* handle = new OsmesaHandle;
  handle->context = context;
  if (!OsmesaMakeCurrent(handle)) {
    if (why) *why = "osmesa: OSMesaMakeCurrent failed";
    OsmesaDestroy(handle);
    return nullptr;
  }
  return handle;
}

bool OsmesaMakeCurrent(OsmesaHandle* handle) {
  return OSMesaMakeCurrent(handle->context, handle->buffer.data(), GL_UNSIGNED_BYTE, 16, 16) ==
         GL_TRUE;
}

void OsmesaDestroy(OsmesaHandle* handle) {
  if (handle == nullptr) return;
  if (handle->context != nullptr) OSMesaDestroyContext(handle->context);
  delete handle;
}

GlProc OsmesaGetProc(const char* name) { return OSMesaGetProcAddress(name); }

}  // namespace viewaware::viz::internal
