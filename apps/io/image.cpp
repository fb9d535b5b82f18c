// Label colours, the checkerboard and PNG encoding (see io/image.hpp and
// io/surfaces.hpp).
#include "io/image.hpp"

#include "checks.hpp"
#include "render_util.hpp"

#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace io {

std::array<float, 3> label_color(int label) {
  if (label < 0) return {0.6f, 0.6f, 0.6f};
  // Golden-ratio hue stepping: consecutive labels land far apart on the hue
  // circle and no two labels share a hue. Fixed saturation and value keep all
  // colours equally bright and clearly distinct from the grey of "no label".
  constexpr double golden = 0.6180339887498949;
  const double hue = std::fmod(0.13 + golden * static_cast<double>(label), 1.0);
  constexpr double saturation = 0.65;
  constexpr double value = 0.92;

  const double h6 = hue * 6.0;
  const int sector = static_cast<int>(h6) % 6;
  const double f = h6 - std::floor(h6);
  const double p = value * (1.0 - saturation);
  const double q = value * (1.0 - saturation * f);
  const double t = value * (1.0 - saturation * (1.0 - f));
  double r = 0.0, g = 0.0, b = 0.0;
  switch (sector) {
    case 0: r = value; g = t; b = p; break;
    case 1: r = q; g = value; b = p; break;
    case 2: r = p; g = value; b = t; break;
    case 3: r = p; g = q; b = value; break;
    case 4: r = t; g = p; b = value; break;
    default: r = value; g = p; b = q; break;
  }
  return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b)};
}

RgbImage checkerboard_image(int size, int squares) {
  constexpr int max_size = 16384;
  if (size < 1 || size > max_size) {
    throw std::invalid_argument("checkerboard_image: size " + std::to_string(size) +
                                " (need 1 to " + std::to_string(max_size) + " pixels)");
  }
  if (squares < 1) {
    throw std::invalid_argument("checkerboard_image: " + std::to_string(squares) +
                                " squares (need at least 1)");
  }
  // Near-white and a saturated blue: far apart in brightness and hue, so
  // each stays recognisable in a shaded, filtered render.
  constexpr std::uint8_t light[3] = {242, 242, 242};
  constexpr std::uint8_t dark[3] = {25, 70, 215};

  RgbImage image;
  image.width = size;
  image.height = size;
  image.rgb.resize(static_cast<std::size_t>(size) * static_cast<std::size_t>(size) * 3);
  for (int y = 0; y < size; ++y) {
    const long long row_square = static_cast<long long>(y) * squares / size;
    for (int x = 0; x < size; ++x) {
      const long long column_square = static_cast<long long>(x) * squares / size;
      const std::uint8_t* c = (row_square + column_square) % 2 == 0 ? light : dark;
      std::uint8_t* pixel =
          image.rgb.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(size) +
                              static_cast<std::size_t>(x)) * 3;
      std::copy(c, c + 3, pixel);
    }
  }
  return image;
}

std::vector<std::uint8_t> encode_png(const RgbImage& image) {
  checks::check_image("encode_png: ", image);
  const vtkSmartPointer<vtkUnsignedCharArray> png =
      render_util::png_bytes("encode_png: cannot encode the image", render_util::to_vtk_image(image));
  const unsigned char* bytes = png->GetPointer(0);
  return std::vector<std::uint8_t>(bytes, bytes + png->GetNumberOfValues());
}

}  // namespace io
