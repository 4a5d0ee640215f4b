/**
 * @class   vtkHybridSceneDescription
 * @brief   a scene file as written: every key's value, defaults applied, nothing read yet
 *
 * vtkHybridSceneParser fills it from the JSON text (see Rendering/Scene/README.md for the format);
 * vtkHybridScene turns it into VTK objects. It is a plain value (no vtkObject): copy it freely.
 * Each member holds the default the scene format documents; the Has* flags say whether the scene
 * gave a key whose default depends on the volume (transfer functions, camera) or is "none".
 * The values are checked by the parser: a description it returns obeys every rule of the format
 * except those that need the volume (camera position against focal point and view up).
 *
 * @sa vtkHybridSceneParser vtkHybridScene
 */

#ifndef vtkHybridSceneDescription_h
#define vtkHybridSceneDescription_h

#include "vtkVolumeMapper.h" // For the blend mode constants
#include "vtkVolumeProperty.h" // For the interpolation constants

#include <array>  // For the transfer function points
#include <string> // For the file and array names
#include <vector> // For the transfer function points

struct vtkHybridSceneDescription
{
  // "volume": the file as written (relative to the scene file's folder) and the array.
  std::string VolumeFile;
  bool HasArray = false; // false: "array" absent or null, the file's active scalars
  std::string Array;

  // "transfer_function": points strictly increasing in scalar; absent: ramps over the data range.
  bool HasColor = false;
  std::vector<std::array<double, 4>> Color; // [scalar, r, g, b]
  bool HasOpacity = false;
  std::vector<std::array<double, 2>> Opacity; // [scalar, opacity]
  bool HasGradientOpacity = false;
  std::vector<std::array<double, 2>> GradientOpacity; // [gradient magnitude, opacity]
  double UnitDistance = 1.0;
  int Interpolation = VTK_LINEAR_INTERPOLATION;

  // "blend_mode", as a vtkVolumeMapper constant.
  int BlendMode = vtkVolumeMapper::COMPOSITE_BLEND;

  // "shading".
  bool Shade = false;
  double Ambient = 0.1;
  double Diffuse = 0.7;
  double Specular = 0.2;
  double SpecularPower = 10.0;

  // "camera": position and focal point default from the volume's bounds (vtkHybridScene).
  bool HasPosition = false;
  double Position[3] = { 0, 0, 0 };
  bool HasFocalPoint = false;
  double FocalPoint[3] = { 0, 0, 0 };
  double ViewUp[3] = { 0, 0, 1 };
  double ViewAngle = 30.0;
  bool Parallel = false;
  bool HasParallelScale = false;
  double ParallelScale = 1.0;

  // "image".
  int Width = 512;
  int Height = 512;
  double Background[3] = { 0, 0, 0 };

  // "sampling".
  double SampleDistance = 0.5;
  int SlabSteps = 16;
  bool Jitter = false;
  double ImageSampleDistance = 1.0; // pixels between rays, in [1, 32]

  // "volume_matrix", row-major; HasMatrix false: absent or null (identity).
  bool HasMatrix = false;
  double Matrix[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
};

#endif
// VTK-HeaderTest-Exclude: vtkHybridSceneDescription.h
