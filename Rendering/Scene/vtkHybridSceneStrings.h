// Small string helpers shared by the scene parser, the volume reader and the scene (private to
// HybridVR::RenderingScene: not installed, not wrapped).

#ifndef vtkHybridSceneStrings_h
#define vtkHybridSceneStrings_h

#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>

namespace vtkHybridSceneStrings
{
// "text" in double quotes, as keys and names appear in messages.
inline std::string Quote(const std::string& text)
{
  return "\"" + text + "\"";
}

// A number as it appears in messages: up to 10 significant digits.
inline std::string Number(double value)
{
  std::ostringstream os;
  os.precision(10);
  os << value;
  return os.str();
}

inline std::string Lower(std::string text)
{
  std::transform(text.begin(), text.end(), text.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

inline bool EndsWith(const std::string& text, const std::string& tail)
{
  return text.size() >= tail.size() &&
    text.compare(text.size() - tail.size(), tail.size(), tail) == 0;
}
} // namespace vtkHybridSceneStrings

#endif
// VTK-HeaderTest-Exclude: vtkHybridSceneStrings.h
