// Private: OSMesa in its own translation unit (GL/osmesa.h includes GL/gl.h, which must not
// meet glad's header).
#pragma once

#include <string>

namespace viewaware::viz::internal {

struct OsmesaHandle;
using GlProc = void (*)();

// A GL 3.3 core context on OSMesa; nullptr and `why` on failure.
OsmesaHandle* OsmesaCreate(std::string* why);
bool OsmesaMakeCurrent(OsmesaHandle* handle);
void OsmesaDestroy(OsmesaHandle* handle);
GlProc OsmesaGetProc(const char* name);

}  // namespace viewaware::viz::internal
