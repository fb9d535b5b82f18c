#pragma once
// A PNG read back as RGB pixels, rows from the top, for tests that look at
// rendered images.
#include <catch2/catch.hpp>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace embed::testing {

using Rgb = std::array<int, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  ///< rows from the top
  Rgb at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
};

/// The image a reader set to a file or a memory buffer decodes.
inline Image decode_png(vtkPNGReader* reader) {
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  int dims[3];
  data->GetDimensions(dims);
  REQUIRE(dims[2] == 1);
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(data->GetPointData()->GetScalars());
  REQUIRE(scalars != nullptr);
  const int channels = scalars->GetNumberOfComponents();
  REQUIRE(channels >= 3);
  Image image;
  image.width = dims[0];
  image.height = dims[1];
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) {
      // VTK keeps rows from the bottom.
      const unsigned char* p =
          scalars->GetPointer(0) + (static_cast<std::size_t>(dims[1] - 1 - y) * dims[0] + x) * channels;
      image.pixels.push_back({p[0], p[1], p[2]});
    }
  return image;
}

inline Image read_png(const std::string& path) {
  vtkNew<vtkPNGReader> reader;
  REQUIRE(reader->CanReadFile(path.c_str()) != 0);
  reader->SetFileName(path.c_str());
  return decode_png(reader);
}

inline Image read_png_bytes(const std::vector<std::uint8_t>& png) {
  vtkNew<vtkPNGReader> reader;
  reader->SetMemoryBuffer(png.data());
  reader->SetMemoryBufferLength(static_cast<vtkIdType>(png.size()));
  return decode_png(reader);
}

}  // namespace embed::testing
