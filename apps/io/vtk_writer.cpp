// VTK XML PolyData writers (see io/vtk_writer.hpp).
#include "io/vtk_writer.hpp"

#include "checks.hpp"
#include "writer_util.hpp"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <string>
#include <vector>

namespace io {

namespace {

using checks::check_polygon_surface;
using checks::check_polylines;
using checks::check_surface;
using checks::where;
using writer_util::make_cell_array;
using writer_util::make_polygon_polydata;
using writer_util::make_vtk_points;
using writer_util::write_polydata;

template <typename ArrayType, typename Value>
void add_cell_array(vtkPolyData* poly, const std::string& name, const std::vector<Value>& values) {
  vtkNew<ArrayType> array;
  array->SetName(name.c_str());
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    array->SetValue(static_cast<vtkIdType>(i), values[i]);
  }
  poly->GetCellData()->AddArray(array);
}

}  // namespace

void write_vtp(const std::string& path, const LabeledSurface& surface, const std::string& label_name) {
  check_surface("write_vtp", path, surface);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_vtk_points(surface.points));

  poly->SetPolys(make_cell_array(surface.triangles));

  if (!surface.face_labels.empty()) {
    add_cell_array<vtkIntArray>(poly, label_name, surface.face_labels);
  }
  write_polydata(path, poly);
}

void write_vtp(const std::string& path, const LabeledPolylines& lines, const std::string& id_name) {
  check_polylines("write_vtp", path, lines);

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(make_vtk_points(lines.points));

  // Each line is one cell of the Lines array, i.e. a polyline (VTK reports
  // a two-point one as VTK_LINE, which is the same thing).
  poly->SetLines(make_cell_array(lines.lines));

  if (!lines.line_ids.empty()) {
    add_cell_array<vtkIntArray>(poly, id_name, lines.line_ids);
  }
  write_polydata(path, poly);
}

void write_vtp(const std::string& path, const PolygonSurface& surface) {
  check_polygon_surface(where("write_vtp", path), surface);
  vtkSmartPointer<vtkPolyData> poly = make_polygon_polydata(surface);
  for (const auto& [name, values] : surface.int_cell_data) {
    add_cell_array<vtkIntArray>(poly, name, values);
  }
  for (const auto& [name, values] : surface.double_cell_data) {
    add_cell_array<vtkDoubleArray>(poly, name, values);
  }
  write_polydata(path, poly);
}

}  // namespace io
