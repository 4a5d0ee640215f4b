/**
 * @class   vtkHybridSceneParser
 * @brief   parses and validates a hybridvr scene file (JSON) into a vtkHybridSceneDescription
 *
 * vtkHybridSceneParser has one job: JSON text in, a checked vtkHybridSceneDescription out, or a
 * one-line message saying what is wrong. It reads no file (the volume included) and makes no VTK
 * object. The format, its defaults and its rules are those of Rendering/Scene/README.md:
 *
 * - the text must be one JSON object; duplicate keys (at any depth) and unknown keys are errors
 *   (an unknown key's message suggests the closest known one, or lists the known keys);
 * - only "volume.file" is required; every other key takes its default when left out, and `null`
 *   is accepted where the default is null ("volume.array", "volume_matrix");
 * - every value is checked for its type and range: numbers must be finite, transfer-function
 *   points strictly increasing in scalar, the volume matrix affine and invertible.
 *
 * Messages name the key, the rule and the value found, without the scene's name (vtkHybridScene
 * puts it in front), e.g. `"camera.view_angle" must be a number in (0, 180), got "abc"`.
 * A value shown in a message is cut at 60 characters; it is written without recursion, so a
 * value nested 100,000 deep costs neither stack nor time.
 *
 * @code{.cpp}
 * vtkNew<vtkHybridSceneParser> parser;
 * if (!parser->Parse(text))
 * {
 *   std::cerr << parser->GetErrorMessage() << "\n";
 * }
 * const vtkHybridSceneDescription& scene = parser->GetDescription();
 * @endcode
 *
 * @sa vtkHybridSceneDescription vtkHybridScene
 */

#ifndef vtkHybridSceneParser_h
#define vtkHybridSceneParser_h

#include "hybridvrRenderingSceneModule.h" // For export macro
#include "vtkHybridSceneDescription.h"    // For the description
#include "vtkObject.h"

#include <string> // For the error message

class HYBRIDVRRENDERINGSCENE_EXPORT vtkHybridSceneParser : public vtkObject
{
public:
  static vtkHybridSceneParser* New();
  vtkTypeMacro(vtkHybridSceneParser, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Parse and check a scene. Return 1 on success (GetDescription() holds the scene), else 0:
   * GetErrorMessage() says why and GetDescription() holds the defaults.
   */
  int Parse(const std::string& text);

  /**
   * The scene of the last successful Parse(); the defaults before one, or after a failure.
   */
  const vtkHybridSceneDescription& GetDescription() const { return this->Description; }

  /**
   * One line naming the problem of the last failed Parse(); "" after a success.
   */
  const char* GetErrorMessage() const { return this->ErrorMessage.c_str(); }

  /**
   * The scene file's name of a vtkVolumeMapper blend mode ("composite", "mip", "minip",
   * "average", "additive"), or "unknown".
   */
  static const char* GetBlendModeName(int blendMode);

protected:
  vtkHybridSceneParser();
  ~vtkHybridSceneParser() override;

  vtkHybridSceneDescription Description;
  std::string ErrorMessage;

private:
  vtkHybridSceneParser(const vtkHybridSceneParser&) = delete;
  void operator=(const vtkHybridSceneParser&) = delete;
};

#endif
