// Tests vtkOIIOImageWriter and vtkOIIOImageReader: PNG/EXR/TIFF round trips, file orientation
// (checked with OpenImageIO directly), values, metadata, error cases leaving no file behind.
#include "TestOIIOHelpers.h"

#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageWriter.h"

#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkRTAnalyticSource.h"
#include "vtkUnsignedCharArray.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>

#include <unistd.h> // geteuid

namespace fs = std::filesystem;
using oiiotest::ErrorCatcher;

namespace
{
constexpr int W = 8;
constexpr int H = 6;

// A pattern that tells rows, columns and channels apart; G grows with the VTK row, so the
// bottom row (y = 0) has G = 0 and the top row G = 1.
float Pattern(int x, int y, int c)
{
  switch (c)
  {
    case 0:
      return static_cast<float>(x) / (W - 1);
    case 1:
      return static_cast<float>(y) / (H - 1);
    case 2:
      return 0.25f + 0.01f * static_cast<float>(x + y);
    default:
      return 0.2f + 0.1f * static_cast<float>(y);
  }
}

double Quantize8(double v)
{
  v = std::min(1.0, std::max(0.0, v));
  return std::floor(v * 255.0 + 0.5) / 255.0;
}

// Reads a file with OpenImageIO directly: returns the pixels as float, file row order (top
// first), without premultiplying alpha.
std::vector<float> ReadWithOIIO(const std::string& fileName, OIIO::ImageSpec& spec)
{
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto input = OIIO::ImageInput::open(fileName, &config);
  if (!input)
  {
    std::cerr << "OpenImageIO cannot open " << fileName << ": " << OIIO::geterror() << "\n";
    return {};
  }
  spec = input->spec();
  std::vector<float> pixels(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  input->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
  input->close();
  return pixels;
}

bool NoTemporaryLeft(const fs::path& dir)
{
  for (const auto& name : oiiotest::ListDirectory(dir))
  {
    if (name.find(".tmp-") != std::string::npos)
    {
      std::cerr << "temporary file left behind: " << (dir / name) << "\n";
      return false;
    }
  }
  return true;
}

void TestRoundTrip(const fs::path& dir, const std::string& extension)
{
  const std::string label = "round trip " + extension + ": ";
  auto image = oiiotest::MakeFloatImage(W, H, 4, Pattern);
  const fs::path file = dir / ("pattern" + extension);

  vtkNew<vtkOIIOImageWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(file.string().c_str());
  writer->SetAttribute("hybridvr:camera", "position 1 2 3; focal 0 0 0\nview_up 0 0 1");
  writer->SetAttribute("hybridvr:mapper", "hybrid");
  writer->SetAttribute("hybridvr:window", "egl");
  writer->SetAttribute("hybridvr:frame_ms", 12.3);
  writer->SetAttribute("hybridvr:samples", 42);
  OIIO_CHECK(writer->GetNumberOfAttributes() == 5, label << "attribute count");
  OIIO_CHECK(writer->GetAttributeValue("hybridvr:frame_ms") == "12.3", label << "double as text");
  OIIO_CHECK(writer->Write() == 1, label << writer->GetErrorMessage());
  OIIO_CHECK(std::string(writer->GetErrorMessage()).empty(), label << "error after success");
  OIIO_CHECK(fs::is_regular_file(file), label << "file missing");
  OIIO_CHECK(NoTemporaryLeft(dir), label << "temporary file");

  // The file, seen by OpenImageIO itself: row 0 is the TOP of the view (VTK row H-1).
  OIIO::ImageSpec spec;
  std::vector<float> top = ReadWithOIIO(file.string(), spec);
  OIIO_CHECK(spec.width == W && spec.height == H && spec.nchannels == 4, label << "size");
  const bool eightBit = extension == ".png";
  OIIO_CHECK(spec.format == (eightBit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT),
    label << "stored type " << spec.format.c_str());
  OIIO_CHECK(spec.channelnames.size() == 4 && spec.channelnames[0] == "R" &&
      spec.channelnames[3] == "A",
    label << "channel names");
  if (top.size() == static_cast<size_t>(W) * H * 4)
  {
    double worst = 0.0;
    for (int fy = 0; fy < H; ++fy)
    {
      const int vy = H - 1 - fy;
      for (int x = 0; x < W; ++x)
      {
        for (int c = 0; c < 4; ++c)
        {
          const double expected = eightBit ? Quantize8(Pattern(x, vy, c)) : Pattern(x, vy, c);
          const double got = top[(static_cast<size_t>(fy) * W + x) * 4 + c];
          worst = std::max(worst, std::fabs(got - expected));
        }
      }
    }
    OIIO_CHECK(worst <= 1e-6, label << "file values/orientation differ by " << worst);
    // Explicitly: the first row of the file is the top (G = 1), the last the bottom (G = 0).
    OIIO_CHECK_NEAR(top[1], 1.0, 1e-6, label << "G of file row 0");
    OIIO_CHECK_NEAR(top[(static_cast<size_t>(H - 1) * W) * 4 + 1], 0.0, 1e-6,
      label << "G of the last file row");
  }
  OIIO_CHECK(spec.get_string_attribute("Software") == "hybridvr", label << "Software");

  // The reader: back to VTK's orientation and values.
  vtkNew<vtkOIIOImageReader> reader;
  reader->SetFileName(file.string().c_str());
  reader->Update();
  OIIO_CHECK(std::string(reader->GetErrorMessage()).empty(), label << reader->GetErrorMessage());
  vtkImageData* back = reader->GetOutput();
  int dims[3];
  back->GetDimensions(dims);
  OIIO_CHECK(dims[0] == W && dims[1] == H && dims[2] == 1, label << "reader size");
  OIIO_CHECK(back->GetPointData()->GetScalars() &&
      back->GetPointData()->GetScalars()->GetDataType() == VTK_FLOAT &&
      back->GetPointData()->GetScalars()->GetNumberOfComponents() == 4,
    label << "reader scalars");
  if (dims[0] == W && dims[1] == H)
  {
    double worst = 0.0;
    for (int y = 0; y < H; ++y)
    {
      for (int x = 0; x < W; ++x)
      {
        for (int c = 0; c < 4; ++c)
        {
          const double expected = eightBit ? Quantize8(Pattern(x, y, c)) : Pattern(x, y, c);
          worst = std::max(worst, std::fabs(oiiotest::Sample(back, x, y, c) - expected));
        }
      }
    }
    OIIO_CHECK(worst <= 1e-6, label << "reader values differ by " << worst);
  }

  // Metadata, through the reader (TIFF keeps it in the packed ImageDescription).
  OIIO_CHECK(reader->GetAttribute("Software") == "hybridvr", label << "Software via reader");
  OIIO_CHECK(reader->GetAttribute("hybridvr:camera") ==
      "position 1 2 3; focal 0 0 0\nview_up 0 0 1",
    label << "camera attribute: '" << reader->GetAttribute("hybridvr:camera") << "'");
  OIIO_CHECK(reader->GetAttribute("hybridvr:mapper") == "hybrid", label << "mapper attribute");
  OIIO_CHECK(reader->GetAttribute("hybridvr:window") == "egl", label << "window attribute");
  OIIO_CHECK(std::fabs(std::stod("0" + reader->GetAttribute("hybridvr:frame_ms")) - 12.3) < 1e-9,
    label << "frame_ms attribute: '" << reader->GetAttribute("hybridvr:frame_ms") << "'");
  OIIO_CHECK(reader->GetAttribute("hybridvr:samples") == "42", label << "samples attribute");
  // And directly in the file for the formats that store metadata natively.
  if (extension != ".tif")
  {
    OIIO_CHECK(spec.get_string_attribute("hybridvr:mapper") == "hybrid",
      label << "mapper attribute in the file");
  }
  if (extension == ".exr")
  {
    const OIIO::ParamValue* p = spec.find_attribute("hybridvr:samples");
    OIIO_CHECK(p && p->type() == OIIO::TypeDesc::INT, label << "typed int in EXR");
    const OIIO::ParamValue* d = spec.find_attribute("hybridvr:frame_ms");
    OIIO_CHECK(d && d->type().basetype == OIIO::TypeDesc::DOUBLE, label << "typed double in EXR");
  }
}

void TestScalarTypes(const fs::path& dir)
{
  // unsigned char RGB goes to PNG unchanged and to EXR as value / 255.
  vtkNew<vtkImageData> image;
  image->SetDimensions(5, 3, 1);
  vtkNew<vtkUnsignedCharArray> bytes;
  bytes->SetNumberOfComponents(3);
  bytes->SetNumberOfTuples(15);
  for (vtkIdType i = 0; i < 45; ++i)
  {
    bytes->SetValue(i, static_cast<unsigned char>((i * 37) % 256));
  }
  image->GetPointData()->SetScalars(bytes);
  for (const char* ext : { ".png", ".exr" })
  {
    const fs::path file = dir / (std::string("bytes") + ext);
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputData(image);
    writer->SetFileName(file.string().c_str());
    OIIO_CHECK(writer->Write() == 1, ext << ": " << writer->GetErrorMessage());
    vtkNew<vtkOIIOImageReader> reader;
    reader->SetFileName(file.string().c_str());
    reader->Update();
    vtkImageData* back = reader->GetOutput();
    OIIO_CHECK(reader->GetNumberOfChannels() == 3, ext << ": channels");
    double worst = 0.0;
    for (int y = 0; y < 3; ++y)
    {
      for (int x = 0; x < 5; ++x)
      {
        for (int c = 0; c < 3; ++c)
        {
          const double expected = oiiotest::Sample(image, x, y, c) / 255.0;
          worst = std::max(worst, std::fabs(oiiotest::Sample(back, x, y, c) - expected));
        }
      }
    }
    OIIO_CHECK(worst <= 1e-7, ext << ": unsigned char values differ by " << worst);
  }

  // double, one channel, values outside [0,1]: PNG clamps, EXR keeps them.
  vtkNew<vtkImageData> grey;
  grey->SetDimensions(4, 2, 1);
  vtkNew<vtkDoubleArray> values;
  values->SetNumberOfTuples(8);
  const double samples[8] = { -0.5, 0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 0.1 };
  for (int i = 0; i < 8; ++i)
  {
    values->SetValue(i, samples[i]);
  }
  grey->GetPointData()->SetScalars(values);
  for (const char* ext : { ".png", ".exr", ".tif" })
  {
    const fs::path file = dir / (std::string("grey") + ext);
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputData(grey);
    writer->SetFileName(file.string().c_str());
    OIIO_CHECK(writer->Write() == 1, ext << ": " << writer->GetErrorMessage());
    vtkNew<vtkOIIOImageReader> reader;
    reader->SetFileName(file.string().c_str());
    reader->Update();
    OIIO_CHECK(reader->GetNumberOfChannels() == 1, ext << ": one channel");
    OIIO_CHECK(reader->GetChannelName(0) == "Y", ext << ": channel name " << reader->GetChannelName(0));
    vtkImageData* back = reader->GetOutput();
    for (int i = 0; i < 8; ++i)
    {
      const double expected =
        std::string(ext) == ".png" ? Quantize8(samples[i]) : static_cast<float>(samples[i]);
      OIIO_CHECK_NEAR(oiiotest::Sample(back, i % 4, i / 4, 0), expected, 1e-7,
        ext << ": grey sample " << i);
    }
  }

  // UInt16 PNG on request.
  {
    const fs::path file = dir / "pattern16.png";
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputData(oiiotest::MakeFloatImage(W, H, 4, Pattern));
    writer->SetFileName(file.string().c_str());
    writer->SetPixelTypeToUInt16();
    OIIO_CHECK(writer->Write() == 1, "16-bit png: " << writer->GetErrorMessage());
    vtkNew<vtkOIIOImageReader> reader;
    reader->SetFileName(file.string().c_str());
    reader->Update();
    OIIO_CHECK(reader->GetFileDataType() == "uint16", "16-bit png: " << reader->GetFileDataType());
    OIIO_CHECK_NEAR(oiiotest::Sample(reader->GetOutput(), 3, 2, 0), Pattern(3, 2, 0), 0.5 / 65535.0,
      "16-bit png value");
  }
}

void TestPipelineSource(const fs::path& dir)
{
  // A real upstream algorithm (not SetInputData): the writer must pull the whole extent.
  vtkNew<vtkRTAnalyticSource> source;
  source->SetWholeExtent(0, 15, 0, 9, 0, 0);
  const fs::path file = dir / "wavelet.exr";
  vtkNew<vtkOIIOImageWriter> writer;
  writer->SetInputConnection(source->GetOutputPort());
  writer->SetFileName(file.string().c_str());
  OIIO_CHECK(writer->Write() == 1, "pipeline: " << writer->GetErrorMessage());
  vtkNew<vtkOIIOImageReader> reader;
  reader->SetFileName(file.string().c_str());
  reader->Update();
  OIIO_CHECK(reader->GetWidth() == 16 && reader->GetHeight() == 10, "pipeline: size");
  source->Update();
  OIIO_CHECK_NEAR(oiiotest::Sample(reader->GetOutput(), 3, 7, 0),
    oiiotest::Sample(source->GetOutput(), 3, 7, 0), 1e-3, "pipeline: value");

  // Writing again replaces the file.
  source->SetWholeExtent(0, 4, 0, 3, 0, 0);
  OIIO_CHECK(writer->Write() == 1, "rewrite: " << writer->GetErrorMessage());
  reader->Modified();
  reader->Update();
  OIIO_CHECK(reader->GetWidth() == 5 && reader->GetHeight() == 4, "rewrite: new size");
  OIIO_CHECK(NoTemporaryLeft(dir), "rewrite: temporary file");
}

void ExpectWriteError(const fs::path& dir, vtkImageData* image, const std::string& fileName,
  const std::string& phrase, bool connectInput = true, bool fileExists = false)
{
  vtkNew<vtkOIIOImageWriter> writer;
  ErrorCatcher errors(writer);
  if (connectInput)
  {
    writer->SetInputData(image);
  }
  writer->SetFileName(fileName.empty() ? nullptr : fileName.c_str());
  const auto before = oiiotest::ListDirectory(dir);
  const int result = writer->Write();
  const std::string message = writer->GetErrorMessage();
  OIIO_CHECK(result == 0, "'" << fileName << "' should fail (" << phrase << ")");
  OIIO_CHECK(message.find(phrase) != std::string::npos,
    "'" << fileName << "': message '" << message << "' lacks '" << phrase << "'");
  OIIO_CHECK(errors.Count >= 1 && errors.Last.find(phrase) != std::string::npos,
    "'" << fileName << "': vtkErrorMacro not raised with the message");
  OIIO_CHECK(fileName.empty() || fileExists || !fs::exists(fileName),
    "'" << fileName << "': a file was left behind");
  OIIO_CHECK(oiiotest::ListDirectory(dir) == before, "'" << fileName << "': directory changed");
}

void TestErrors(const fs::path& dir)
{
  auto good = oiiotest::MakeFloatImage(W, H, 4, Pattern);
  const std::string inDir = (dir / "x").string();

  ExpectWriteError(dir, good, inDir + ".xyz", "no OpenImageIO plugin writes '.xyz'");
  ExpectWriteError(dir, good, inDir, "no extension");
  ExpectWriteError(dir, good, (dir / "missing" / "x.png").string(), "does not exist");
  // /proc accepts no new files, even for root (chmod would not stop root).
  {
    vtkNew<vtkOIIOImageWriter> writer;
    ErrorCatcher errors(writer);
    writer->SetInputData(good);
    writer->SetFileName("/proc/hybridvr_oiio_test.png");
    OIIO_CHECK(writer->Write() == 0, "unwritable directory should fail");
    OIIO_CHECK(std::string(writer->GetErrorMessage()).find("cannot create a file in the directory") !=
        std::string::npos,
      "unwritable directory message: " << writer->GetErrorMessage());
    OIIO_CHECK(!fs::exists("/proc/hybridvr_oiio_test.png"), "file in /proc");
  }
  // A read-only folder (only meaningful when not root: root writes anywhere).
  if (::geteuid() != 0)
  {
    const fs::path locked = dir / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    ExpectWriteError(locked, good, (locked / "x.png").string(), "cannot create a file");
    fs::permissions(locked, fs::perms::owner_all);
  }
  ExpectWriteError(dir, good, "", "no file name");
  ExpectWriteError(dir, good, inDir + ".png", "no input connected", false);

  vtkNew<vtkImageData> empty;
  ExpectWriteError(dir, empty, inDir + ".png", "empty");

  vtkNew<vtkImageData> noScalars;
  noScalars->SetDimensions(4, 4, 1);
  ExpectWriteError(dir, noScalars, inDir + ".png", "no point scalars");

  vtkNew<vtkImageData> ints;
  ints->SetDimensions(4, 4, 1);
  vtkNew<vtkIntArray> intArray;
  intArray->SetNumberOfTuples(16);
  intArray->FillValue(3);
  ints->GetPointData()->SetScalars(intArray);
  ExpectWriteError(dir, ints, inDir + ".png", "of type int");

  auto five = oiiotest::MakeFloatImage(4, 4, 5, [](int, int, int) { return 0.5f; });
  ExpectWriteError(dir, five, inDir + ".exr", "5 components");

  vtkNew<vtkImageData> volume;
  volume->SetDimensions(4, 4, 3);
  vtkNew<vtkFloatArray> volumeArray;
  volumeArray->SetNumberOfTuples(48);
  volumeArray->FillValue(0.5f);
  volume->GetPointData()->SetScalars(volumeArray);
  ExpectWriteError(dir, volume, inDir + ".exr", "3 slices");

  // An existing file is left untouched by a failed write.
  const fs::path existing = dir / "existing.png";
  {
    vtkNew<vtkOIIOImageWriter> writer;
    writer->SetInputData(good);
    writer->SetFileName(existing.string().c_str());
    OIIO_CHECK(writer->Write() == 1, "existing: " << writer->GetErrorMessage());
  }
  const auto size = fs::file_size(existing);
  ExpectWriteError(dir, ints, existing.string(), "of type int", true, true);
  OIIO_CHECK(fs::is_regular_file(existing) && fs::file_size(existing) == size,
    "a failed write changed an existing file");
}

void TestReaderErrors(const fs::path& dir)
{
  vtkNew<vtkOIIOImageReader> reader;
  ErrorCatcher errors(reader);
  reader->SetFileName((dir / "does-not-exist.png").string().c_str());
  reader->Update();
  OIIO_CHECK(std::string(reader->GetErrorMessage()).find("does not exist") != std::string::npos,
    "missing file message: " << reader->GetErrorMessage());
  OIIO_CHECK(errors.Count >= 1, "missing file: no vtkErrorMacro");
  OIIO_CHECK(reader->GetErrorCode() != 0, "missing file: error code");
  OIIO_CHECK(reader->GetOutput()->GetNumberOfPoints() == 0, "missing file: output not empty");

  const fs::path junk = dir / "junk.png";
  {
    std::ofstream out(junk);
    out << "this is not a PNG file\n";
  }
  errors.Reset();
  reader->SetFileName(junk.string().c_str());
  reader->Update();
  OIIO_CHECK(std::string(reader->GetErrorMessage()).find("cannot read") != std::string::npos,
    "junk file message: " << reader->GetErrorMessage());
  OIIO_CHECK(errors.Count >= 1, "junk file: no vtkErrorMacro");
  OIIO_CHECK(!vtkOIIOImageReader::CanReadFile(junk.string().c_str()), "CanReadFile(junk)");
  OIIO_CHECK(vtkOIIOImageWriter::CanWriteFile("a.exr") && !vtkOIIOImageWriter::CanWriteFile("a.xyz"),
    "CanWriteFile");

  // A good file after a bad one clears the error.
  reader->SetFileName((dir / "pattern.png").string().c_str());
  reader->Update();
  OIIO_CHECK(std::string(reader->GetErrorMessage()).empty(), "error not cleared");
  OIIO_CHECK(reader->GetOutput()->GetNumberOfPoints() == W * H, "good file after bad one");
}
}

int TestOIIOImageWriter(int, char*[])
{
  const fs::path dir = oiiotest::FreshDirectory("TestOIIOImageWriter");
  for (const char* ext : { ".png", ".exr", ".tif" })
  {
    TestRoundTrip(dir, ext);
  }
  TestScalarTypes(dir);
  TestPipelineSource(dir);
  TestErrors(dir);
  TestReaderErrors(dir);
  return oiiotest::Finish("TestOIIOImageWriter");
}

int main(int argc, char* argv[])
{
  return TestOIIOImageWriter(argc, argv);
}
