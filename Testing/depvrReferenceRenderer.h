#ifndef depvrReferenceRenderer_h
#define depvrReferenceRenderer_h

// The independent implementation of the optical model that tests compare the renderer with:
// depvr::GroundTruthRenderer (Modules/Rendering), a plain double-precision ray caster that
// shares only the camera frame with DependentRenderingImageFilter. These names are the tests'.

#include "depvrGroundTruthRenderer.h"

namespace depvr
{
namespace testing
{
using ReferenceSettings = GroundTruthRenderer::Settings;
using ReferencePixel = GroundTruthRenderer::Pixel;
using ReferenceRenderer = GroundTruthRenderer;
} // namespace testing
} // namespace depvr

#endif
