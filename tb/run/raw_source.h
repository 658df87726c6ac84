// frames.bt656 in `dm642tb run`: a camera's raw BT.656 capture files as its source. The bytes
// go onto the BT.656 wire as they are, instead of the TVP5150 model's encoding of a picture.
#pragma once

#include "models/tvp5150/camera.h"
#include "tb/scenario/scenario.h"

namespace dm642 {

// Frame k is frame slot k mod N of the camera's files taken in order (N = scenario.frames
// .distinct); each slot is read from disk when the camera reaches it, so a long run holds one
// frame per camera. A file that became unreadable after loading is an InputError.
Tvp5150Camera::RawProvider raw_capture_source(const Scenario& scenario, unsigned camera);

}  // namespace dm642
