// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsBrickMap.h"

namespace vdls
{

std::vector<unsigned char> BrickMap::Occupancy(
  const std::function<bool(double, double)>& visible) const
{
  std::vector<unsigned char> out(this->Min.size(), 0);
  for (size_t c = 0; c < out.size(); ++c)
  {
    if (this->Min[c] <= this->Max[c] && visible(this->Min[c], this->Max[c]))
    {
      out[c] = 255;
    }
  }
  return out;
}

} // namespace vdls
