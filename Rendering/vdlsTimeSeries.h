// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsTimeSeries.h
 * @brief  Time series (TimeSeriesAdaptive): which frames of changing data pay for the
 *         preprocessing that only pays back over many frames of the same data, without GL.
 *
 * Each drawn frame reports the version of its data (the scalar array and its modification
 * time). A version that arrives while the one before was drawn fewer than SettleFrames
 * frames is a step of a playback: its first SettleFrames - 1 frames are drawn light (the
 * mapper leaves out the homo-region pass, whose hull arrives too late to pay back, and
 * clips rays to the hull of the visible min-max bricks instead), and from its SettleFrames-th
 * frame on it counts as still and is drawn with every acceleration (the regions then computed
 * in the background as for any new data). The first version, and a version after one drawn
 * SettleFrames frames or more, is drawn with every acceleration from its first frame: a
 * single edit of the data is not a playback.
 *
 * Only frames count, not seconds: a step shown once, twice or three times is played back
 * however long its frames take. It decides nothing about the picture: every acceleration is
 * exact, so light and full frames of a version are the same picture up to rounding.
 */
#ifndef vdlsTimeSeries_h
#define vdlsTimeSeries_h

#include <cstdint> // For the modification time

namespace vdls
{

class TimeSeriesPolicy
{
public:
  /** What a frame's data is: its array (compared, never dereferenced) and modification time. */
  struct Version
  {
    const void* Array = nullptr;
    std::uint64_t Time = 0;
    bool operator==(const Version& o) const { return Array == o.Array && Time == o.Time; }
  };

  /** Frames a version is drawn before it counts as still (at least 1; 1: never light). */
  void SetSettleFrames(int frames) { this->SettleFrames = frames < 1 ? 1 : frames; }
  int GetSettleFrames() const { return this->SettleFrames; }

  /**
   * A frame of data `v`; `counts` false for a further pass of the same frame (a selection
   * pass, a later stage of depth peeling), which is drawn as the frame is and not counted.
   * Returns true when the frame is to be drawn light (a playback step not yet still).
   */
  bool Frame(const Version& v, bool counts = true);

  /** The last Frame()'s answer. */
  bool GetLight() const { return this->Light; }
  /** Whether the current version is a step of a playback (light until it settles). */
  bool GetPlayback() const { return this->Playback; }
  /** Frames counted of the current version. */
  int GetFramesOfVersion() const { return this->Frames; }
  /** Versions seen, and frames drawn light, so far. */
  int GetNumberOfVersions() const { return this->Versions; }
  int GetNumberOfLightFrames() const { return this->LightFrames; }

  /** Forgets the versions seen (the next frame is drawn as the first of new data). */
  void Reset();

private:
  int SettleFrames = 3;
  Version Current;
  int Frames = 0;
  int Versions = 0;
  int LightFrames = 0;
  bool Playback = false;
  bool Light = false;
};

} // namespace vdls

#endif
