// VTK-HeaderTest-Exclude: vtkHybridSceneFiles.h
// What the scene layer asks of a path before it reads anything from it (private to
// HybridVR::RenderingScene: not installed, not wrapped): is it a regular file, and if not, what
// is it. A device (/dev/zero, /dev/urandom) reads without end and a FIFO blocks the first read:
// both are refused from their stat() alone, before any open().

#ifndef vtkHybridSceneFiles_h
#define vtkHybridSceneFiles_h

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace vtkHybridSceneFiles
{
// What a stat() result is, as messages name it: "a regular file", "a folder", "a FIFO", ...
inline const char* KindName(mode_t mode)
{
  if (S_ISREG(mode))
  {
    return "a regular file";
  }
  if (S_ISDIR(mode))
  {
    return "a folder";
  }
  if (S_ISCHR(mode))
  {
    return "a character device";
  }
  if (S_ISBLK(mode))
  {
    return "a block device";
  }
  if (S_ISFIFO(mode))
  {
    return "a FIFO";
  }
  if (S_ISSOCK(mode))
  {
    return "a socket";
  }
  return "not a file";
}

enum class Kind
{
  Missing,
  Regular,
  Folder,
  Other
};

// The kind of `path`, symbolic links followed. `what` gets the words for a message: "a FIFO",
// "a link to /dev/zero, a character device", or strerror() when stat() fails.
inline Kind Classify(const std::string& path, std::string& what)
{
  struct stat target;
  if (::stat(path.c_str(), &target) != 0)
  {
    what = std::strerror(errno);
    return Kind::Missing;
  }
  what = KindName(target.st_mode);
  struct stat link;
  if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode) && !S_ISREG(target.st_mode) &&
    !S_ISDIR(target.st_mode))
  {
    char buffer[4096];
    const ssize_t n = ::readlink(path.c_str(), buffer, sizeof(buffer) - 1);
    if (n > 0)
    {
      what = "a link to " + std::string(buffer, static_cast<size_t>(n)) + ", " + what;
    }
  }
  if (S_ISREG(target.st_mode))
  {
    return Kind::Regular;
  }
  return S_ISDIR(target.st_mode) ? Kind::Folder : Kind::Other;
}

// The size of a regular file in bytes (-1 when stat() fails).
inline long long Size(const std::string& path)
{
  struct stat target;
  return ::stat(path.c_str(), &target) == 0 ? static_cast<long long>(target.st_size) : -1;
}

// A byte count as messages show it: "123 bytes", "1.5 MiB", "3.2 GiB", "888178.4 TiB".
inline std::string Bytes(double bytes)
{
  const char* units[] = { "bytes", "KiB", "MiB", "GiB", "TiB" };
  int unit = 0;
  while (bytes >= 1024.0 && unit < 4)
  {
    bytes /= 1024.0;
    ++unit;
  }
  char text[64];
  if (unit == 0)
  {
    std::snprintf(text, sizeof(text), "%.0f bytes", bytes);
  }
  else
  {
    std::snprintf(text, sizeof(text), "%.1f %s", bytes, units[unit]);
  }
  return text;
}
} // namespace vtkHybridSceneFiles

#endif
