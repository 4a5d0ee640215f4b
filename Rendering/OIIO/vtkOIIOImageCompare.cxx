#include "vtkOIIOImageCompare.h"

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOIIOImageReader.h"
#include "vtkOIIOImageUtilities.h"
#include "vtkOIIOImageWriter.h"
#include "vtkObjectFactory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

vtkStandardNewMacro(vtkOIIOImageCompare);

namespace
{
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(double value)
{
  if (std::isinf(value))
  {
    return value > 0 ? "inf" : "-inf";
  }
  if (std::isnan(value))
  {
    return "nan";
  }
  std::ostringstream stream;
  stream.precision(6);
  stream << value;
  return stream.str();
}

const char* ChannelLabel(int nc, int c)
{
  static const char* labels[4][4] = { { "Y", "", "", "" }, { "Y", "A", "", "" },
    { "R", "G", "B", "" }, { "R", "G", "B", "A" } };
  return labels[nc - 1][c];
}
}

//------------------------------------------------------------------------------
vtkOIIOImageCompare::vtkOIIOImageCompare()
  : Threshold(1.0 / 255.0)
  , DiffScale(10.0)
{
  this->ResetResults();
}

//------------------------------------------------------------------------------
vtkOIIOImageCompare::~vtkOIIOImageCompare() = default;

//------------------------------------------------------------------------------
void vtkOIIOImageCompare::ResetResults()
{
  this->RMSE = NaN;
  this->MaxAbsError = NaN;
  this->PSNR = NaN;
  this->NumberOfPixelsAboveThreshold = 0;
  this->NumberOfPixels = 0;
  this->NumberOfChannels = 0;
  this->Width = 0;
  this->Height = 0;
  this->ChannelRMSE.clear();
  this->ChannelMaxAbsError.clear();
  this->ErrorMessage.clear();
  this->DiffImage = nullptr;
}

//------------------------------------------------------------------------------
int vtkOIIOImageCompare::Fail(const std::string& message)
{
  this->ErrorMessage = message;
  vtkErrorMacro(<< message);
  return 0;
}

//------------------------------------------------------------------------------
double vtkOIIOImageCompare::GetChannelRMSE(int channel) const
{
  return channel >= 0 && channel < static_cast<int>(this->ChannelRMSE.size())
    ? this->ChannelRMSE[channel]
    : NaN;
}

//------------------------------------------------------------------------------
double vtkOIIOImageCompare::GetChannelMaxAbsError(int channel) const
{
  return channel >= 0 && channel < static_cast<int>(this->ChannelMaxAbsError.size())
    ? this->ChannelMaxAbsError[channel]
    : NaN;
}

//------------------------------------------------------------------------------
int vtkOIIOImageCompare::CompareImages(vtkImageData* image, vtkImageData* reference)
{
  this->ResetResults();
  hybridvr_oiio::FloatImage a, b;
  std::string error;
  if (!hybridvr_oiio::ToFloatImage(image, a, error))
  {
    return this->Fail("cannot compare: image: " + error);
  }
  if (!hybridvr_oiio::ToFloatImage(reference, b, error))
  {
    return this->Fail("cannot compare: reference: " + error);
  }
  if (a.Width != b.Width || a.Height != b.Height)
  {
    return this->Fail("cannot compare: the image is " + std::to_string(a.Width) + "x" +
      std::to_string(a.Height) + " but the reference is " + std::to_string(b.Width) + "x" +
      std::to_string(b.Height));
  }
  if (a.Channels != b.Channels)
  {
    return this->Fail("cannot compare: the image has " + std::to_string(a.Channels) +
      " channels but the reference has " + std::to_string(b.Channels));
  }

  const int w = a.Width;
  const int h = a.Height;
  const int nc = a.Channels;
  const vtkIdType npix = static_cast<vtkIdType>(w) * h;
  std::vector<double> sumSquares(nc, 0.0);
  std::vector<double> maxAbs(nc, 0.0);
  vtkIdType above = 0;

  hybridvr_oiio::FloatImage diff;
  diff.Width = w;
  diff.Height = h;
  diff.Channels = 3;
  diff.Pixels.resize(static_cast<size_t>(npix) * 3);
  const double scale = this->DiffScale;
  auto shade = [scale](double d) { return static_cast<float>(std::min(1.0, scale * d)); };

  for (vtkIdType p = 0; p < npix; ++p)
  {
    double pixelMax = 0.0;
    double abs[4] = { 0.0, 0.0, 0.0, 0.0 };
    for (int c = 0; c < nc; ++c)
    {
      const size_t i = static_cast<size_t>(p) * nc + c;
      const double va = a.Pixels[i];
      const double vb = b.Pixels[i];
      double d = 0.0;
      if (!(va == vb))
      {
        d = std::fabs(va - vb);
        if (std::isnan(d))
        {
          d = (std::isnan(va) && std::isnan(vb)) ? 0.0 : 1.0;
        }
      }
      abs[c] = d;
      sumSquares[c] += d * d;
      maxAbs[c] = std::max(maxAbs[c], d);
      pixelMax = std::max(pixelMax, d);
    }
    if (pixelMax > this->Threshold)
    {
      ++above;
    }
    float* out = diff.Pixels.data() + static_cast<size_t>(p) * 3;
    if (nc >= 3)
    {
      const double alpha = nc == 4 ? abs[3] : 0.0;
      for (int c = 0; c < 3; ++c)
      {
        out[c] = shade(std::max(abs[c], alpha));
      }
    }
    else
    {
      out[0] = out[1] = out[2] = shade(pixelMax);
    }
  }

  double total = 0.0;
  this->ChannelRMSE.resize(nc);
  this->ChannelMaxAbsError.resize(nc);
  double overallMax = 0.0;
  for (int c = 0; c < nc; ++c)
  {
    total += sumSquares[c];
    this->ChannelRMSE[c] = std::sqrt(sumSquares[c] / static_cast<double>(npix));
    this->ChannelMaxAbsError[c] = maxAbs[c];
    overallMax = std::max(overallMax, maxAbs[c]);
  }
  const double mse = total / (static_cast<double>(npix) * nc);
  this->RMSE = std::sqrt(mse);
  this->MaxAbsError = overallMax;
  this->PSNR = mse > 0.0 ? -10.0 * std::log10(mse) : std::numeric_limits<double>::infinity();
  this->NumberOfPixelsAboveThreshold = above;
  this->NumberOfPixels = npix;
  this->NumberOfChannels = nc;
  this->Width = w;
  this->Height = h;
  this->DiffImage = hybridvr_oiio::ToImageData(diff, "Difference");
  return 1;
}

//------------------------------------------------------------------------------
int vtkOIIOImageCompare::CompareFiles(const char* imageFile, const char* referenceFile)
{
  this->ResetResults();
  vtkNew<vtkOIIOImageReader> readers[2];
  const char* names[2] = { imageFile, referenceFile };
  const char* roles[2] = { "image", "reference" };
  for (int i = 0; i < 2; ++i)
  {
    if (!names[i] || !*names[i])
    {
      return this->Fail(std::string("cannot compare: no ") + roles[i] + " file name");
    }
    // The reader's own error output would repeat ours.
    hybridvr_oiio::SilenceErrors(readers[i]);
    readers[i]->SetFileName(names[i]);
    readers[i]->Update();
    if (*readers[i]->GetErrorMessage())
    {
      return this->Fail(
        std::string("cannot compare: ") + roles[i] + ": " + readers[i]->GetErrorMessage());
    }
  }
  return this->CompareImages(readers[0]->GetOutput(), readers[1]->GetOutput());
}

//------------------------------------------------------------------------------
vtkImageData* vtkOIIOImageCompare::GetDiffImage()
{
  return this->DiffImage;
}

//------------------------------------------------------------------------------
int vtkOIIOImageCompare::WriteDiffImage(const char* fileName)
{
  if (!this->DiffImage)
  {
    this->ErrorMessage = "no diff image: no successful comparison yet";
    vtkErrorMacro(<< this->ErrorMessage);
    return 0;
  }
  vtkNew<vtkOIIOImageWriter> writer;
  writer->SetInputData(this->DiffImage);
  writer->SetFileName(fileName);
  writer->SetAttribute("hybridvr:diff_scale", this->DiffScale);
  if (!writer->Write())
  {
    this->ErrorMessage = writer->GetErrorMessage();
    return 0;
  }
  return 1;
}

//------------------------------------------------------------------------------
std::string vtkOIIOImageCompare::GetSummary() const
{
  if (this->NumberOfPixels == 0)
  {
    return this->ErrorMessage.empty() ? std::string("no comparison") : this->ErrorMessage;
  }
  std::ostringstream s;
  const int nc = this->NumberOfChannels;
  s << "RMSE=" << Format(this->RMSE) << " (";
  for (int c = 0; c < nc; ++c)
  {
    s << (c ? " " : "") << ChannelLabel(nc, c) << " " << Format(this->ChannelRMSE[c]);
  }
  s << ") max=" << Format(this->MaxAbsError) << " (";
  for (int c = 0; c < nc; ++c)
  {
    s << (c ? " " : "") << ChannelLabel(nc, c) << " " << Format(this->ChannelMaxAbsError[c]);
  }
  s << ") PSNR=" << Format(this->PSNR) << " dB, " << this->NumberOfPixelsAboveThreshold << " of "
    << this->NumberOfPixels << " pixels differ by more than " << Format(this->Threshold) << " ("
    << this->Width << "x" << this->Height << ", " << nc << " channels)";
  return s.str();
}

//------------------------------------------------------------------------------
bool vtkOIIOImageCompare::IsBlank(vtkImageData* image)
{
  hybridvr_oiio::FloatImage pixels;
  std::string error;
  if (!hybridvr_oiio::ToFloatImage(image, pixels, error))
  {
    return true;
  }
  const int nc = pixels.Channels;
  const int colours = (nc == 2 || nc == 4) ? nc - 1 : nc;
  const size_t count = static_cast<size_t>(pixels.Width) * pixels.Height;
  for (size_t p = 1; p < count; ++p)
  {
    for (int c = 0; c < colours; ++c)
    {
      if (!(pixels.Pixels[p * nc + c] == pixels.Pixels[c]))
      {
        return false;
      }
    }
  }
  return true;
}

//------------------------------------------------------------------------------
void vtkOIIOImageCompare::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "DiffScale: " << this->DiffScale << "\n";
  os << indent << "RMSE: " << this->RMSE << "\n";
  os << indent << "MaxAbsError: " << this->MaxAbsError << "\n";
  os << indent << "PSNR: " << this->PSNR << "\n";
  os << indent << "NumberOfPixelsAboveThreshold: " << this->NumberOfPixelsAboveThreshold << "\n";
  os << indent << "NumberOfPixels: " << this->NumberOfPixels << "\n";
  os << indent << "NumberOfChannels: " << this->NumberOfChannels << "\n";
  os << indent << "Width: " << this->Width << "\n";
  os << indent << "Height: " << this->Height << "\n";
  for (size_t c = 0; c < this->ChannelRMSE.size(); ++c)
  {
    os << indent << "Channel " << c << ": RMSE " << this->ChannelRMSE[c] << ", max "
       << this->ChannelMaxAbsError[c] << "\n";
  }
  os << indent << "ErrorMessage: " << this->ErrorMessage << "\n";
  os << indent << "DiffImage: " << this->DiffImage.GetPointer() << "\n";
}
