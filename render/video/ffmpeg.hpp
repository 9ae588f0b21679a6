// MP4 (H.264) from numbered PNG frames, through the ffmpeg binary (libx264 in Debian's build).
#pragma once

#include <string>

namespace rl::render {

struct VideoOptions {
  int fps = 10;
  int crf = 20;                  // x264 quality: lower is better, 18–23 is visually clean
  std::string ffmpeg = "ffmpeg"; // binary, looked up in PATH
};

// `pattern` is a printf pattern of the frames, e.g. "/out/displacement_%06d.png", numbered from 0.
// Writes `mp4` and returns nothing; throws with the tail of ffmpeg's log on failure. Odd frame
// sizes are padded to even (yuv420p needs it).
void encode_mp4(const std::string& pattern, const std::string& mp4, const VideoOptions& opt = {});

} // namespace rl::render
