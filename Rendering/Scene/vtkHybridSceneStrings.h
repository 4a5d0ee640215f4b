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
// "text" in double quotes, as keys and names appear in messages; control characters (a key
// may hold "\n") are written as JSON escapes, so that a message stays one line.
inline std::string Quote(const std::string& text)
{
  std::string quoted = "\"";
  for (const char c : text)
  {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '\n')
    {
      quoted += "\\n";
    }
    else if (c == '\r')
    {
      quoted += "\\r";
    }
    else if (c == '\t')
    {
      quoted += "\\t";
    }
    else if (u < 0x20 || u == 0x7f)
    {
      const char* hex = "0123456789abcdef";
      quoted += "\\u00";
      quoted += hex[u >> 4];
      quoted += hex[u & 15];
    }
    else
    {
      quoted += c;
    }
  }
  return quoted + "\"";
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
