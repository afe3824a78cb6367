// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsTimeSeries.h"

namespace vdls
{

bool TimeSeriesPolicy::Frame(const Version& v, bool counts)
{
  if (this->Versions == 0 || !(v == this->Current))
  {
    // New data: a step of a playback when the version before had not settled yet.
    this->Playback = this->Versions > 0 && this->Frames < this->SettleFrames;
    this->Current = v;
    this->Frames = 0;
    ++this->Versions;
  }
  if (counts)
  {
    ++this->Frames;
  }
  this->Light = this->Playback && this->Frames < this->SettleFrames;
  if (this->Light && counts)
  {
    ++this->LightFrames;
  }
  return this->Light;
}

void TimeSeriesPolicy::Reset()
{
  const int settle = this->SettleFrames;
  *this = TimeSeriesPolicy();
  this->SettleFrames = settle;
}

} // namespace vdls
