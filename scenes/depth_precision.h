// depth_precision.h — how finely a perspective camera's float depth buffer
// separates distances, and the warning a scene gets when that is poor where
// its objects are (docs/numerics.md, "Depth precision"). A reference
// renders every scene a conforming OpenGL driver renders: a near plane far
// below the far plane is not refused, it is drawn with the resolution it
// gives, and the user is told what that is.
// Inputs: the camera as the file states it, object bounds -> the resolution
// at a distance, and the warning text. Does not: change the camera.
#pragma once

#include <string>
#include <vector>

#include "scenes/scene.h"

namespace tessera::scenes {

// The smallest difference of eye distance d (along the view axis, the clip
// w) that float window depth still separates: one float step of the stored
// depth (2^-24 near 1 for standard depth, and the coarser of the rounded
// z_ndc's step / 2 and the stored value's in the OpenGL range; one ulp of
// the small stored value ~near / d for reversed depth in [0, w]) over
// |dz/dd| = f n / ((f - n) d^2).
// Infinity from the distance on where standard depth rounds to the far
// plane's value (about n 2^24: the depth test then drops the fragment).
// Perspective cameras only.
double depthStepAt(const CameraSettings& camera, double d);

// The distance beyond which every depth equals the far plane's (standard
// depth and the OpenGL-range conventions), or infinity (reversed [0, w]).
double depthCollapseDistance(const CameraSettings& camera);

// Warnings for `scene` (each "FILE: camera.near: ..."): when the camera's
// near / far ratio is below the limit under which part of [near, far] cannot
// be told apart (near < far 2^-20; with reversed [0, w] depth,
// near < far 2^-100, where near / far stops being a normal float), the
// depth step at the nearest and farthest object distance and where depth
// collapses, and how to get more. Empty otherwise, and for orthographic
// cameras (linear depth).
std::vector<std::string> depthPrecisionWarnings(const Scene& scene);

}  // namespace tessera::scenes
