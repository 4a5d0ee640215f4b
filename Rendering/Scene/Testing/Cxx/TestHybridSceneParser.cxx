// TestHybridSceneParser: the scene parser alone (no file is read): every default, every key,
// the exact message of every rule, and values nested 100,000 deep (a recursive formatter
// overflows the stack there).

#include "vtkHybridSceneParser.h"
#include "hybridSceneTestCheck.h"

#include "vtkNew.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

namespace
{
const std::string Minimal = R"({"volume": {"file": "head.vti"}})";

std::string With(const std::string& rest)
{
  return R"({"volume": {"file": "head.vti"}, )" + rest + "}";
}

// Parse must fail with exactly `expected` (or, when `prefixOnly`, a message starting with it),
// leave the defaults in the description, and a later success must clear the message.
void ExpectError(const std::string& json, const std::string& expected, bool prefixOnly = false)
{
  vtkNew<vtkHybridSceneParser> parser;
  const int ok = parser->Parse(json);
  const std::string message = parser->GetErrorMessage();
  const bool matches = prefixOnly ? message.rfind(expected, 0) == 0 : message == expected;
  if (ok || !matches || message.find('\n') != std::string::npos)
  {
    std::cerr << "expected error [" << expected << "]" << (prefixOnly ? " (prefix)" : "")
              << "\n  for " << json.substr(0, 200) << "\n  got ok=" << ok << " ["
              << message.substr(0, 300) << "]\n";
    ++Failures;
  }
  CHECK(parser->GetDescription().VolumeFile.empty());
  CHECK(parser->Parse(Minimal) == 1 && std::string(parser->GetErrorMessage()).empty());
}

// Every default, compared with the values the scene format documents (not with the
// description's own initializers, so that a wrong default there fails here).
void TestDefaults()
{
  vtkNew<vtkHybridSceneParser> parser;
  CHECK(parser->Parse(Minimal) == 1);
  CHECK(std::string(parser->GetErrorMessage()).empty());
  const vtkHybridSceneDescription& d = parser->GetDescription();
  CHECK(d.VolumeFile == "head.vti");
  CHECK(!d.HasArray && d.Array.empty());
  CHECK(!d.HasColor && d.Color.empty());
  CHECK(!d.HasOpacity && d.Opacity.empty());
  CHECK(!d.HasGradientOpacity && d.GradientOpacity.empty());
  CHECK(d.UnitDistance == 1.0);
  CHECK(d.Interpolation == VTK_LINEAR_INTERPOLATION);
  CHECK(d.BlendMode == vtkVolumeMapper::COMPOSITE_BLEND);
  CHECK(!d.Shade);
  CHECK(d.Ambient == 0.1 && d.Diffuse == 0.7 && d.Specular == 0.2 && d.SpecularPower == 10.0);
  CHECK(!d.HasPosition && !d.HasFocalPoint);
  CHECK(d.ViewUp[0] == 0.0 && d.ViewUp[1] == 0.0 && d.ViewUp[2] == 1.0);
  CHECK(d.ViewAngle == 30.0);
  CHECK(!d.Parallel && !d.HasParallelScale && d.ParallelScale == 1.0);
  CHECK(d.Width == 512 && d.Height == 512);
  CHECK(d.Background[0] == 0.0 && d.Background[1] == 0.0 && d.Background[2] == 0.0);
  CHECK(d.SampleDistance == 0.5 && d.SlabSteps == 16 && !d.Jitter);
  CHECK(!d.HasMatrix);
  for (int i = 0; i < 16; ++i)
  {
    CHECK(d.Matrix[i] == ((i % 5 == 0) ? 1.0 : 0.0));
  }

  // Empty sections and explicit nulls are the defaults too.
  CHECK(parser->Parse(R"({"volume": {"file": "head.vti", "array": null}, "transfer_function": {},
    "shading": {}, "camera": {}, "image": {}, "sampling": {}, "volume_matrix": null})") == 1);
  CHECK(!parser->GetDescription().HasArray && !parser->GetDescription().HasMatrix);
  CHECK(parser->GetDescription().Width == 512 && parser->GetDescription().SlabSteps == 16);
}

void TestEveryKey()
{
  vtkNew<vtkHybridSceneParser> parser;
  const int ok = parser->Parse(R"({
    "volume": {"file": "data/ct.nii.gz", "array": "density"},
    "transfer_function": {"color": [[0, 1, 0, 0], [10, 0, 1, 0.5]], "opacity": [[-5, 0], [3, 0.25]],
      "gradient_opacity": [[0, 0.2], [2, 1]], "unit_distance": 2.5, "interpolation": "nearest"},
    "blend_mode": "minip",
    "shading": {"enabled": true, "ambient": 0.3, "diffuse": 0.6, "specular": 0.4, "specular_power": 20},
    "camera": {"position": [0, -50, 1e-3], "focal_point": [1, 2, 3], "view_up": [0, 1, 0],
      "view_angle": 45, "parallel_projection": true, "parallel_scale": 7},
    "image": {"width": 64, "height": 16384, "background": [0.1, 0.2, 1]},
    "sampling": {"sample_distance": 0.25, "slab_steps": 2147483647, "jitter": true},
    "volume_matrix": [2,0,0,1, 0,1,0,2, 0,0,1,3, 0,0,0,1]})");
  CHECK(ok == 1);
  if (!ok)
  {
    std::cerr << parser->GetErrorMessage() << "\n";
    return;
  }
  const vtkHybridSceneDescription& d = parser->GetDescription();
  CHECK(d.VolumeFile == "data/ct.nii.gz" && d.HasArray && d.Array == "density");
  CHECK(d.HasColor && d.Color.size() == 2 && d.Color[1][0] == 10 && d.Color[1][3] == 0.5);
  CHECK(d.HasOpacity && d.Opacity.size() == 2 && d.Opacity[0][0] == -5 && d.Opacity[1][1] == 0.25);
  CHECK(d.HasGradientOpacity && d.GradientOpacity.size() == 2 && d.GradientOpacity[0][1] == 0.2);
  CHECK(d.UnitDistance == 2.5 && d.Interpolation == VTK_NEAREST_INTERPOLATION);
  CHECK(d.BlendMode == vtkVolumeMapper::MINIMUM_INTENSITY_BLEND);
  CHECK(d.Shade && d.Ambient == 0.3 && d.Diffuse == 0.6 && d.Specular == 0.4 && d.SpecularPower == 20);
  CHECK(d.HasPosition && d.Position[1] == -50 && d.Position[2] == 1e-3);
  CHECK(d.HasFocalPoint && d.FocalPoint[0] == 1 && d.FocalPoint[2] == 3);
  CHECK(d.ViewUp[1] == 1 && d.ViewAngle == 45 && d.Parallel && d.HasParallelScale && d.ParallelScale == 7);
  CHECK(d.Width == 64 && d.Height == 16384 && d.Background[2] == 1);
  CHECK(d.SampleDistance == 0.25 && d.SlabSteps == 2147483647 && d.Jitter);
  CHECK(d.HasMatrix && d.Matrix[0] == 2 && d.Matrix[3] == 1 && d.Matrix[11] == 3);

  // 4 rows of 4, and every blend mode name.
  CHECK(parser->Parse(With(R"("volume_matrix": [[1,0,0,5],[0,1,0,0],[0,0,1,0],[0,0,0,1]])")) == 1);
  CHECK(parser->GetDescription().Matrix[3] == 5);
  const std::pair<const char*, int> modes[] = { { "composite", vtkVolumeMapper::COMPOSITE_BLEND },
    { "mip", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND },
    { "minip", vtkVolumeMapper::MINIMUM_INTENSITY_BLEND },
    { "average", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND },
    { "additive", vtkVolumeMapper::ADDITIVE_BLEND } };
  for (const auto& mode : modes)
  {
    CHECK(parser->Parse(With("\"blend_mode\": \"" + std::string(mode.first) + "\"")) == 1);
    CHECK(parser->GetDescription().BlendMode == mode.second);
    CHECK(std::string(vtkHybridSceneParser::GetBlendModeName(mode.second)) == mode.first);
  }
  CHECK(std::string(vtkHybridSceneParser::GetBlendModeName(12345)) == "unknown");
}

void TestErrors()
{
  // JSON syntax and structure.
  ExpectError("{\"volume\": ", "invalid JSON: parse error at line 1, column 12", true);
  ExpectError("", "invalid JSON: ", true);
  ExpectError("[1, 2]", "the scene must be a JSON object, got [1,2]");
  ExpectError("{}", "\"volume\" is required (e.g. \"volume\": {\"file\": \"head.vti\"})");
  ExpectError("{\"volume\": {}}", "\"volume.file\" is required");
  ExpectError("{\"volume\": \"head.vti\"}", "\"volume\" must be an object, got \"head.vti\"");
  ExpectError(With(R"("image": {"width": 64, "width": 32})"), "duplicate key \"image.width\"");
  ExpectError(R"({"volume": {"file": "a.vti"}, "volume": {"file": "b.vti"}})", "duplicate key \"volume\"");
  // Unknown keys, with and without a hint.
  ExpectError(With(R"("transfer_function": {"colour": [[0, 1, 1, 1]]})"),
    "unknown key \"transfer_function.colour\" (did you mean \"color\"?)");
  ExpectError(With(R"("lights": [])"),
    "unknown key \"lights\" (known keys: volume, transfer_function, blend_mode, shading, camera, "
    "image, sampling, volume_matrix)");
  ExpectError(R"({"volume": {"file": "head.vti", "format": "vti"}})",
    "unknown key \"volume.format\" (known keys: file, array)");
  ExpectError(With(R"("camera": {"View_Angle": 30})"),
    "unknown key \"camera.View_Angle\" (did you mean \"view_angle\"?)");
  // Types and ranges.
  ExpectError(R"({"volume": {"file": ""}})", "\"volume.file\" must be a non-empty string, got \"\"");
  ExpectError(R"({"volume": {"file": 3}})", "\"volume.file\" must be a non-empty string, got 3");
  ExpectError(R"({"volume": {"file": "a.vti", "array": 1}})", "\"volume.array\" must be a non-empty string, got 1");
  ExpectError(With(R"("camera": {"view_angle": "abc"})"),
    "\"camera.view_angle\" must be a number in [1e-08, 179], got \"abc\"");
  ExpectError(With(R"("camera": {"view_angle": 180})"), "\"camera.view_angle\" must be a number in [1e-08, 179], got 180");
  ExpectError(With(R"("camera": {"view_angle": 0})"), "\"camera.view_angle\" must be a number in [1e-08, 179], got 0");
  ExpectError(With(R"("camera": {"position": [1, 2]})"),
    "\"camera.position\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [1,2]");
  ExpectError(With(R"("camera": {"focal_point": [1, 2, "x"]})"),
    "\"camera.focal_point\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [1,2,\"x\"]");
  ExpectError(With(R"("camera": {"view_up": [0, 0, 0]})"),
    "\"camera.view_up\" must be [x, y, z] (3 numbers) not all 0, got [0,0,0]");
  ExpectError(With(R"("camera": {"parallel_scale": 0})"), "\"camera.parallel_scale\" must be a number in [1e-18, 1e+18], got 0");
  ExpectError(With(R"("camera": {"parallel_projection": 1})"),
    "\"camera.parallel_projection\" must be true or false, got 1");
  ExpectError(With(R"("image": {"width": 0})"), "\"image.width\" must be an integer in [1, 16384], got 0");
  ExpectError(With(R"("image": {"height": 16385})"), "\"image.height\" must be an integer in [1, 16384], got 16385");
  ExpectError(With(R"("image": {"width": 12.5})"), "\"image.width\" must be an integer in [1, 16384], got 12.5");
  ExpectError(With(R"("image": {"background": [0, 0, 2]})"),
    "\"image.background\" must be [r, g, b] with values in [0, 1], got [0,0,2]");
  ExpectError(With(R"("image": [])"), "\"image\" must be an object, got []");
  ExpectError(With(R"("sampling": {"sample_distance": -1})"),
    "\"sampling.sample_distance\" must be a number > 0, got -1");
  ExpectError(With(R"("sampling": {"sample_distance": 1e999})"),
    "invalid JSON: number overflow parsing '1e999'", true);
  ExpectError(With(R"("sampling": {"slab_steps": 0})"), "\"sampling.slab_steps\" must be an integer in [1, inf), got 0");
  ExpectError(With(R"("sampling": {"slab_steps": 2147483648})"),
    "\"sampling.slab_steps\" must be an integer in [1, inf), got 2147483648");
  ExpectError(With(R"("sampling": {"jitter": "yes"})"), "\"sampling.jitter\" must be true or false, got \"yes\"");
  ExpectError(With(R"("transfer_function": {"unit_distance": 0})"),
    "\"transfer_function.unit_distance\" must be a number > 0, got 0");
  ExpectError(With(R"("transfer_function": {"interpolation": "cubic"})"),
    "\"transfer_function.interpolation\" must be one of \"linear\", \"nearest\", got \"cubic\"");
  ExpectError(With(R"("blend_mode": "max")"),
    "\"blend_mode\" must be one of \"composite\", \"mip\", \"minip\", \"average\", \"additive\", got \"max\"");
  ExpectError(With(R"("shading": {"ambient": 1.5})"), "\"shading.ambient\" must be a number in [0, 1], got 1.5");
  ExpectError(With(R"("shading": {"diffuse": -0.1})"), "\"shading.diffuse\" must be a number in [0, 1], got -0.1");
  ExpectError(With(R"("shading": {"specular": null})"), "\"shading.specular\" must be a number in [0, 1], got null");
  ExpectError(With(R"("shading": {"specular_power": 200})"),
    "\"shading.specular_power\" must be a number in [0, 128], got 200");
  ExpectError(With(R"("shading": {"enabled": "true"})"), "\"shading.enabled\" must be true or false, got \"true\"");
  // Transfer function points.
  ExpectError(With(R"("transfer_function": {"opacity": [[0, 0], [1, 1.5]]})"),
    "\"transfer_function.opacity[1]\" must be [scalar, opacity] with opacity in [0, 1], got [1,1.5]");
  ExpectError(With(R"("transfer_function": {"opacity": [[1, 0], [0, 1]]})"),
    "\"transfer_function.opacity\" must be sorted by strictly increasing scalar: point 1 (0) follows 1");
  ExpectError(With(R"("transfer_function": {"opacity": [[0, 0], [0, 1]]})"),
    "\"transfer_function.opacity\" must be sorted by strictly increasing scalar: point 1 (0) follows 0");
  ExpectError(With(R"("transfer_function": {"opacity": []})"),
    "\"transfer_function.opacity\" must be a non-empty array of [scalar, opacity] with opacity in "
    "[0, 1] points, got []");
  ExpectError(With(R"("transfer_function": {"color": [[0, 1, 1]]})"),
    "\"transfer_function.color[0]\" must be [scalar, r, g, b] with r, g, b in [0, 1], got [0,1,1]");
  ExpectError(With(R"("transfer_function": {"color": [[0, 1, -1, 1]]})"),
    "\"transfer_function.color[0]\" must be [scalar, r, g, b] with r, g, b in [0, 1], got [0,1,-1,1]");
  ExpectError(With(R"("transfer_function": {"gradient_opacity": [[-1, 1]]})"),
    "\"transfer_function.gradient_opacity[0]\" must be [gradient magnitude >= 0, opacity] with "
    "opacity in [0, 1], got [-1,1]");
  // Volume matrix.
  const std::string matrixRule =
    "\"volume_matrix\" must be null, 16 numbers or 4 rows of 4 numbers (row-major), got ";
  ExpectError(With(R"("volume_matrix": [1, 2, 3])"), matrixRule + "[1,2,3]");
  ExpectError(With(R"("volume_matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0]])"),
    matrixRule + "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0]]");
  ExpectError(With(R"("volume_matrix": "identity")"), matrixRule + "\"identity\"");
  ExpectError(With(R"("volume_matrix": [0,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1])"),
    "\"volume_matrix\" must be invertible (its determinant is 0)");
  ExpectError(With(R"("volume_matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1])"),
    "\"volume_matrix\" must be affine: its last row must be [0, 0, 0, 1]");
}

// A value shown in a message is cut at 60 characters: 57 and "...".
void TestShownValues()
{
  std::string list;
  for (int i = 0; i < 40; ++i)
  {
    list += (i ? "," : "") + std::to_string(i);
  }
  const std::string shown = ("[" + list + "]").substr(0, 57) + "...";
  ExpectError(With("\"image\": {\"background\": [" + list + "]}"),
    "\"image.background\" must be [r, g, b] with values in [0, 1], got " + shown);
  // Exactly 60 characters are shown whole; 61 are cut.
  const std::string sixty = "\"" + std::string(58, 'a') + "\"";
  ExpectError(With("\"blend_mode\": " + sixty),
    "\"blend_mode\" must be one of \"composite\", \"mip\", \"minip\", \"average\", \"additive\", got " + sixty);
  const std::string sixtyOne = "\"" + std::string(59, 'a') + "\"";
  ExpectError(With("\"blend_mode\": " + sixtyOne),
    "\"blend_mode\" must be one of \"composite\", \"mip\", \"minip\", \"average\", \"additive\", got " +
      sixtyOne.substr(0, 57) + "...");
  // Objects: keys quoted, compact separators.
  ExpectError(With(R"("camera": {"view_angle": {"a": [1, {"b": null}], "c": true}})"),
    "\"camera.view_angle\" must be a number in [1e-08, 179], got {\"a\":[1,{\"b\":null}],\"c\":true}");
}

// 100,000 nested arrays or objects: the parser is iterative, and so must every message that
// shows such a value be (a recursive formatter overflows the stack and kills the process).
void TestDeepNesting()
{
  const int depth = 100000;
  const std::string arrays = std::string(depth, '[') + std::string(depth, ']');
  ExpectError(arrays, "the scene must be a JSON object, got " + std::string(57, '[') + "...");
  ExpectError("{\"volume\": " + arrays + "}", "\"volume\" must be an object, got " + std::string(57, '[') + "...");
  std::string objects;
  for (int i = 0; i < depth; ++i)
  {
    objects += "{\"a\":";
  }
  objects += "1" + std::string(depth, '}');
  std::string shownObjects;
  while (shownObjects.size() < 57)
  {
    shownObjects += "{\"a\":";
  }
  ExpectError(With("\"camera\": {\"view_angle\": " + objects + "}"),
    "\"camera.view_angle\" must be a number in [1e-08, 179], got " + shownObjects.substr(0, 57) + "...");
  // Unclosed: a syntax error, not a crash.
  ExpectError(std::string(depth, '['), "invalid JSON: parse error", true);
}
// The limits of the scene format (Rendering/Scene/README.md, "Resource limits") that the
// parser checks alone, at their edges.
void TestLimits()
{
  vtkNew<vtkHybridSceneParser> parser;
  auto accepts = [&](const std::string& rest) {
    const int ok = parser->Parse(With(rest));
    if (!ok)
    {
      std::cerr << "expected success for " << rest << ", got: " << parser->GetErrorMessage() << "\n";
      ++Failures;
    }
  };
  // Camera coordinates and parallel scale within 1e18 (a squared distance stays finite in
  // float32); view angle in vtkCamera's own [1e-8, 179], which it clamps to without a word.
  accepts(R"("camera": {"position": [1e18, -1e18, 0], "focal_point": [-1e18, 0, 1e18]})");
  ExpectError(With(R"("camera": {"position": [1.0000001e18, 0, 0]})"),
    "\"camera.position\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [1.0000001e+18,0,0]");
  ExpectError(With(R"("camera": {"position": [1e300, 0, 0]})"),
    "\"camera.position\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [1e+300,0,0]");
  ExpectError(With(R"("camera": {"focal_point": [0, 0, -1e300]})"),
    "\"camera.focal_point\" must be [x, y, z] (3 numbers in [-1e+18, 1e+18]), got [0,0,-1e+300]");
  accepts(R"("camera": {"view_up": [1e-300, 0, 1e300]})");
  ExpectError(With(R"("camera": {"view_up": [0, -0.0, 0]})"),
    "\"camera.view_up\" must be [x, y, z] (3 numbers) not all 0, got [0,-0.0,0]");
  accepts(R"("camera": {"view_angle": 1e-8})");
  accepts(R"("camera": {"view_angle": 179})");
  ExpectError(With(R"("camera": {"view_angle": 9e-9})"),
    "\"camera.view_angle\" must be a number in [1e-08, 179], got 9e-09");
  ExpectError(With(R"("camera": {"view_angle": 179.001})"),
    "\"camera.view_angle\" must be a number in [1e-08, 179], got 179.001");
  accepts(R"("camera": {"parallel_scale": 1e-18})");
  accepts(R"("camera": {"parallel_scale": 1e18})");
  ExpectError(With(R"("camera": {"parallel_scale": 1e-19})"),
    "\"camera.parallel_scale\" must be a number in [1e-18, 1e+18], got 1e-19");
  // At most 2^26 pixels (a float RGBA frame of 1 GiB), each side at most 16384.
  accepts(R"("image": {"width": 8192, "height": 8192})");
  accepts(R"("image": {"width": 16384, "height": 4096})");
  ExpectError(With(R"("image": {"width": 8193, "height": 8192})"),
    "\"image.width\" x \"image.height\" must be at most 67108864 pixels (8192 x 8192), got 8193 x 8192");
  ExpectError(With(R"("image": {"width": 16384, "height": 16384})"),
    "\"image.width\" x \"image.height\" must be at most 67108864 pixels (8192 x 8192), got 16384 x 16384");
}

// Inputs the fuzzer (Testing/Fuzz) found breaking a promise of the parser, kept here.
void TestFuzzerFindings()
{
  // A key holding a newline made a two-line message: keys are escaped as JSON writes them.
  ExpectError(With(R"("camera": {"view_a\nngle": 30})"),
    "unknown key \"camera.view_a\\nngle\" (did you mean \"view_angle\"?)");
  ExpectError(With(R"("camera": {"x\u0001\ty": 30})"), "unknown key \"camera.x\\u0001\\ty\" (known keys:",
    true);
  ExpectError(R"({"volume": {"file": "a.vti"}, "a\nb": 1, "a\nb": 2})", "duplicate key \"a\\nb\"");
  // A key of a megabyte is cut in the message as values are.
  const std::string key(1 << 20, 'k');
  ExpectError(With("\"" + key + "\": 1"), "unknown key \"" + key.substr(0, 57) + "...\" (known keys:", true);
}
} // namespace

int main()
{
  TestDefaults();
  TestEveryKey();
  TestErrors();
  TestShownValues();
  TestDeepNesting();
  TestLimits();
  TestFuzzerFindings();
  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return EXIT_FAILURE;
  }
  std::cout << "TestHybridSceneParser: all checks passed\n";
  return EXIT_SUCCESS;
}
