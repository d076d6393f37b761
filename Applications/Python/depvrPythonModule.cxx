// depvr._depvr: the native half of the Python package (Applications/Python/depvr/__init__.py
// is the other). No second implementation: a render is a RenderDescription filled from the
// keyword arguments through the scene parser (DescriptionFromScene, so the command line's defaults,
// parsing and messages), with the volumes held in memory, run by PrepareRender/RunPreparedRender
// and written by WriteRenderResult; register is the command itself (RunRegister). The GIL is
// released while C++ runs; a progress observer takes it back between pieces of the picture to call
// the user's callback and to look for Ctrl-C, and cancels the renderer when either raises.
#include "depvrCommands.h"
#include "depvrPythonVolume.h"
#include "depvrRenderOptionTable.h"
#include "depvrRenderScene.h"
#include "depvrSceneFile.h"
#include "itkCommand.h"
#include "itkImageFileReader.h"
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <cstring>
#include <memory>
#include <type_traits>

namespace py = pybind11;

namespace depvr
{
namespace python
{
namespace
{
using Json = nlohmann::json;

/** A C++ failure carried out of the GIL-free section and raised as a Python exception there. */
struct Failure
{
  PyObject * Type = nullptr;
  std::string Message;
};

/** Where a user error came from decides its Python type: an option's problem (the command line's
 * "--option: why") is a ValueError, a file's (its path first) an OSError. */
Failure
Classify(const std::exception & e, bool inputsStage)
{
  const std::string what = e.what();
  if (dynamic_cast<const CLI::ParseError *>(&e))
  {
    const auto * parse = dynamic_cast<const CLI::ParseError *>(&e);
    return { PyExc_ValueError,
             std::string(parse->get_name() == "RequiredError" ? "missing option" : "options") + ": " + what };
  }
  if (dynamic_cast<const UserError *>(&e))
  {
    const bool option = what.rfind("--", 0) == 0 || what.rfind("scene:", 0) == 0;
    return { option || !inputsStage ? PyExc_ValueError : PyExc_OSError, what };
  }
  if (const auto * itkError = dynamic_cast<const itk::ExceptionObject *>(&e))
    return { PyExc_RuntimeError, std::string("internal: ") + itkError->GetDescription() };
  if (dynamic_cast<const std::bad_alloc *>(&e))
    return { PyExc_MemoryError, "out of memory" };
  if (dynamic_cast<const std::invalid_argument *>(&e))
    return { PyExc_ValueError, what };
  return { PyExc_RuntimeError, std::string("internal: ") + what };
}

[[noreturn]] void
Raise(const Failure & f)
{
  PyErr_SetString(f.Type, f.Message.c_str());
  throw py::error_already_set();
}

/** Between pieces of the picture (ITK's progress events, on the calling thread): the user's
 * callback, then Python's signal handlers (Ctrl-C). An exception from either is kept and the
 * renderer cancelled; the caller raises it once the renderer has stopped. */
class PythonProgress : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PythonProgress);
  using Self = PythonProgress;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  PyObject * Callback = nullptr; // borrowed: the caller's argument outlives the render
  DependentRenderingImageFilter * Renderer = nullptr;
  std::unique_ptr<py::error_already_set> Error;

  void
  Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    Execute(static_cast<const itk::Object *>(caller), event);
  }
  void
  Execute(const itk::Object * caller, const itk::EventObject &) override
  {
    const auto * process = dynamic_cast<const itk::ProcessObject *>(caller);
    py::gil_scoped_acquire gil;
    if (Error)
      return;
    try
    {
      if (Callback && Callback != Py_None && process)
      {
        const py::handle callback(Callback);
        callback(static_cast<double>(process->GetProgress()));
      }
      if (PyErr_CheckSignals() != 0)
        throw py::error_already_set();
    }
    catch (py::error_already_set & e)
    {
      Error = std::make_unique<py::error_already_set>(std::move(e));
      if (Renderer)
        Renderer->Cancel();
    }
  }

protected:
  PythonProgress() = default;
};

/** A finished render: the description, the plan and the result, for the arrays and save(). The
 * volumes (which may point into numpy arrays) and the renderer are dropped when the call returns. */
struct RenderHandle
{
  RenderDescription Description;
  RenderPlan Plan;
  RenderResult Result;
  SceneClock::time_point Start;
};

/** Sets one input of the description: a path, or an in-memory volume with the name the sidecar
 * gives it. */
void
SetVolume(const py::object & volume, const std::string & name, std::string & path, VolumeType::ConstPointer & image)
{
  if (volume.is_none())
    return;
  if (py::isinstance<py::str>(volume))
  {
    path = volume.cast<std::string>();
    return;
  }
  image = ImageOverArray(volume.cast<py::tuple>());
  path = name;
}

/** The description of a render or pick: the keyword arguments (a scene JSON text) parsed as
 * `--scene` parses, then the inputs. Raises ValueError with the command line's message. */
RenderDescription
Describe(RenderCommand command, const std::string & optionsJson, const py::object & reference,
         const std::string & referenceName, const py::object & dependent, const std::string & dependentName,
         const py::object & transform, const std::string & scenePath)
{
  RenderDescription d;
  try
  {
    Json scene = Json::parse(optionsJson);
    // The parser's required options: the reference is set below (a path or a volume in memory),
    // and render's picture may stay in memory (an empty --output is then allowed, see Render).
    const bool outputGiven = scene.contains("output");
    scene["reference"] = "(set below)";
    if (command == RenderCommand::Render && !outputGiven)
      scene["output"] = "(in memory)";
    d = DescriptionFromScene(scene, command);
    if (!outputGiven)
      d.Output.clear();
    SetVolume(reference, referenceName, d.Reference, d.ReferenceImage);
    SetVolume(dependent, dependentName, d.Dependent, d.DependentImage);
    if (py::isinstance<py::str>(transform))
      d.Transform = transform.cast<std::string>();
    else if (!transform.is_none())
      d.TransformObject = TransformFromMatrix(transform.cast<py::sequence>());
    d.Scene = scenePath;
  }
  catch (const py::error_already_set &)
  {
    throw;
  }
  catch (const std::exception & e)
  {
    Raise(Classify(e, false));
  }
  return d;
}

/** Validates, reads, prepares and runs (render) or prepares (pick) with the GIL released. */
template <typename TRun>
void
RunWithoutGil(RenderDescription & d, RenderCommand command, RenderPlan & plan, const py::object & progress,
              TRun && run)
{
  Failure failure;
  PythonProgress::Pointer observer = PythonProgress::New();
  observer->Callback = progress.ptr();
  {
    py::gil_scoped_release release;
    bool inputsStage = false;
    try
    {
      RenderCommandChecks checks;
      checks.OutputOptional = true;
      ValidateRenderDescription(d, command, plan, checks);
      inputsStage = true;
      ReadRenderInputs(d, plan);
      inputsStage = false;
      BuildTransferFunctions(d, plan);
      ConfigureRenderer(d, plan);
      observer->Renderer = plan.Renderer;
      plan.Renderer->AddObserver(itk::ProgressEvent(), observer);
      inputsStage = true; // writing the outputs: a path's problem is an OSError
      run();
    }
    catch (const itk::ProcessAborted &)
    {
      // Cancelled by the observer: its Python exception is raised below.
    }
    catch (const std::exception & e)
    {
      failure = Classify(e, inputsStage);
    }
    // Nothing may point into the caller's arrays once it has them back.
    d.ReferenceImage = nullptr;
    d.DependentImage = nullptr;
    d.TransformObject = nullptr;
    plan.Reference = nullptr;
    plan.Dependent = nullptr;
    plan.Renderer = nullptr;
  }
  if (observer->Error)
    throw std::move(*observer->Error);
  if (failure.Type)
    Raise(failure);
}

std::unique_ptr<RenderHandle>
Render(const std::string & optionsJson, const py::object & reference, const std::string & referenceName,
       const py::object & dependent, const std::string & dependentName, const py::object & transform,
       const std::string & scenePath, const py::object & progress)
{
  auto h = std::make_unique<RenderHandle>();
  h->Start = SceneClock::now();
  h->Description =
    Describe(RenderCommand::Render, optionsJson, reference, referenceName, dependent, dependentName, transform, scenePath);
  RenderHandle & r = *h;
  RunWithoutGil(r.Description, RenderCommand::Render, r.Plan, progress, [&r] {
    r.Result = RunPreparedRender(r.Description, r.Plan);
    if (!r.Description.Output.empty())
      WriteRenderResult(r.Description, r.Plan, r.Result, r.Start);
  });
  return h;
}

std::string
Pick(const std::string & optionsJson, const py::object & reference, const std::string & referenceName,
     const py::object & dependent, const std::string & dependentName, const py::object & transform,
     const std::string & scenePath)
{
  RenderDescription d =
    Describe(RenderCommand::Pick, optionsJson, reference, referenceName, dependent, dependentName, transform, scenePath);
  RenderPlan plan;
  std::string json;
  RunWithoutGil(d, RenderCommand::Pick, plan, py::none(), [&] {
    const auto u = static_cast<unsigned int>(plan.PickPixel[0]), v = static_cast<unsigned int>(plan.PickPixel[1]);
    const auto result = plan.Renderer->Pick(u, v);
    json = PickJson(result, u, v, plan.Reference, plan.NeedDependent ? plan.Dependent.GetPointer() : nullptr,
                    plan.Transform)
             .dump();
  });
  return json;
}

/** Writes the result as `depvr render` does: the picture, the intermediate images asked for, the
 * sidecars; the paths checked as the command line checks them first. */
void
Save(RenderHandle & h, const std::string & output, const std::string & outReference, const std::string & outDependent,
     const std::string & outDepth, const std::string & outTermination)
{
  RenderDescription d = h.Description;
  d.Output = output;
  d.OutReference = outReference;
  d.OutDependent = outDependent;
  d.OutDepth = outDepth;
  d.OutTermination = outTermination;
  Failure failure;
  {
    py::gil_scoped_release release;
    bool writing = false;
    try
    {
      RenderPlan checked;
      ValidateRenderDescription(d, RenderCommand::Render, checked);
      writing = true;
      h.Plan.Outputs = checked.Outputs;
      WriteRenderResult(d, h.Plan, h.Result, h.Start);
    }
    catch (const std::exception & e)
    {
      failure = Classify(e, writing);
    }
  }
  if (failure.Type)
    Raise(failure);
}

/** A copy of a 2D ITK image's buffer as an H x W x components numpy array. */
template <typename TComponent, typename TImage>
py::array_t<TComponent>
PictureArray(const TImage * image, py::ssize_t components)
{
  if (!image)
    throw std::runtime_error("depvr: the result has no such image");
  const auto size = image->GetLargestPossibleRegion().GetSize();
  std::vector<py::ssize_t> shape{ static_cast<py::ssize_t>(size[1]), static_cast<py::ssize_t>(size[0]) };
  if (components > 1)
    shape.push_back(components);
  py::array_t<TComponent> out(shape);
  static_assert(sizeof(typename TImage::PixelType) % sizeof(TComponent) == 0, "pixel of whole components");
  std::memcpy(out.mutable_data(), image->GetBufferPointer(), sizeof(typename TImage::PixelType) * size[0] * size[1]);
  return out;
}

py::list
RenderOptions()
{
  const RenderDescription defaults;
  py::list options;
  for (const RenderOption & spec : RenderOptionTable())
  {
    py::dict o;
    o["name"] = spec.Name;
    o["unit"] = spec.Unit;
    o["help"] = spec.Help;
    o["required"] = spec.Required;
    py::list commands;
    for (const auto & c : { std::make_pair(RenderCommand::Render, "render"), std::make_pair(RenderCommand::Bench, "bench"),
                            std::make_pair(RenderCommand::Pick, "pick") })
      if (OptionBelongsTo(spec, c.first))
        commands.append(c.second);
    o["commands"] = commands;
    std::visit(
      [&](auto member) {
        const auto & value = defaults.*member;
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<T, std::string>)
          o["kind"] = "text";
        else if constexpr (std::is_same_v<T, double>)
          o["kind"] = "number";
        else if constexpr (std::is_same_v<T, bool>)
          o["kind"] = "flag";
        else if constexpr (std::is_same_v<T, std::vector<std::string>>)
          o["kind"] = "list";
        else
          o["kind"] = "integer";
        o["default"] = value;
      },
      spec.Target);
    options.append(o);
  }
  return options;
}

py::tuple
Read(const std::string & path, uint64_t frame, const std::string & series, const std::string & memoryLimit)
{
  Failure failure;
  VolumeType::Pointer image;
  VolumeHeader header;
  {
    py::gil_scoped_release release;
    bool reading = false;
    try
    {
      ReadOptions options;
      options.Frame = frame;
      options.Series = series;
      options.MemoryLimitBytes = ParseMemorySize(memoryLimit, "memory_limit");
      reading = true;
      header = ReadVolumeHeader(path, options);
      image = ReadVolume(path, options);
    }
    catch (const std::exception & e)
    {
      failure = Classify(e, reading);
    }
  }
  if (failure.Type)
    Raise(failure);
  py::dict h;
  h["path"] = header.Path;
  h["format"] = header.Format;
  h["pixel_type"] = header.PixelType;
  h["components"] = header.Components;
  h["dimensions"] = header.Dimensions;
  h["size"] = header.Size;
  h["frames"] = header.Frames;
  h["frame"] = frame;
  h["sform_code"] = header.SformCode;
  h["qform_code"] = header.QformCode;
  h["affine_from"] = header.AffineFrom;
  h["scaling_from"] = header.ScalingFrom;
  h["slope"] = header.Slope;
  h["intercept"] = header.Intercept;
  h["series_uid"] = header.SeriesUID;
  h["dicom_files"] = header.DicomFiles;
  h["photometric"] = header.Photometric;
  std::vector<double> origin(3), spacing(3), direction(9);
  for (unsigned int a = 0; a < 3; ++a)
  {
    origin[a] = image->GetOrigin()[a];
    spacing[a] = image->GetSpacing()[a];
    for (unsigned int b = 0; b < 3; ++b)
      direction[3 * a + b] = image->GetDirection()(a, b);
  }
  return py::make_tuple(ArrayOfVolume(image), origin, spacing, direction, h);
}

/** A command as the command line runs it (its options, checks and files): register, slices. */
void
RunCommand(int (*command)(const std::vector<std::string> &), const std::vector<std::string> & args)
{
  Failure failure;
  {
    py::gil_scoped_release release;
    try
    {
      command(args);
    }
    catch (const std::exception & e)
    {
      failure = Classify(e, true);
      if (failure.Message.rfind("register:", 0) == 0)
        failure.Type = PyExc_RuntimeError; // the registration itself failed (no overlap, no contrast)
    }
  }
  if (failure.Type)
    Raise(failure);
}

py::array_t<double>
ReadTransform(const std::string & path)
{
  try
  {
    return MatrixOfTransform(ReadAffineTransform(path));
  }
  catch (const std::exception & e)
  {
    Raise(Classify(e, true));
  }
}

/** A picture file (PNG) as an H x W x 3 uint8 array: what `depvr slices` wrote. */
py::array_t<uint8_t>
ReadPicture(const std::string & path)
{
  PictureType::Pointer picture;
  Failure failure;
  {
    py::gil_scoped_release release;
    try
    {
      auto reader = itk::ImageFileReader<PictureType>::New();
      reader->SetFileName(path);
      reader->Update();
      picture = reader->GetOutput();
    }
    catch (const std::exception & e)
    {
      failure = { PyExc_OSError, path + ": " + e.what() };
    }
  }
  if (failure.Type)
    Raise(failure);
  return PictureArray<uint8_t>(picture.GetPointer(), 3);
}

/** A 4x4 LPS matrix (16 numbers) as an ITK transform file, for the commands that read one. */
void
WriteTransformFile(const py::sequence & matrix, const std::string & path)
{
  const auto transform = TransformFromMatrix(matrix);
  try
  {
    AtomicOutputs files;
    files.WriteTransform(transform, path);
    files.Commit();
  }
  catch (const std::exception & e)
  {
    Raise(Classify(e, true));
  }
}

void
WriteVolume(const py::tuple & volume, const std::string & path)
{
  VolumeType::Pointer image = ImageOverArray(volume);
  Failure failure;
  {
    py::gil_scoped_release release;
    try
    {
      AtomicOutputs files;
      files.Write(image, path);
      files.Commit();
    }
    catch (const std::exception & e)
    {
      failure = Classify(e, true);
    }
    image = nullptr;
  }
  if (failure.Type)
    Raise(failure);
}
} // namespace
} // namespace python
} // namespace depvr

PYBIND11_MODULE(_depvr, m)
{
  using namespace depvr::python;
  m.doc() = "Native half of the depvr package: use the functions of depvr, not these.";
  m.attr("version") = DEPVR_VERSION;
  m.def("render_options", &RenderOptions, "The option table of depvr render, bench and pick, with defaults.");
  py::class_<RenderHandle>(m, "RenderHandle")
    .def("picture", [](const RenderHandle & h) { return PictureArray<uint8_t>(h.Result.Picture.GetPointer(), 3); })
    .def("reference", [](const RenderHandle & h) { return PictureArray<float>(h.Result.Reference.GetPointer(), 4); })
    .def("dependent", [](const RenderHandle & h) { return PictureArray<float>(h.Result.Dependent.GetPointer(), 4); })
    .def("depth", [](const RenderHandle & h) { return PictureArray<float>(h.Result.Depth.GetPointer(), 1); })
    .def("termination",
         [](const RenderHandle & h) { return PictureArray<float>(h.Result.Termination.GetPointer(), 3); })
    .def("sidecar", [](const RenderHandle & h) { return h.Result.Sidecar.dump(); })
    .def("save", &Save, py::arg("output"), py::arg("output_reference") = "", py::arg("output_dependent") = "",
         py::arg("output_depth") = "", py::arg("output_termination") = "");
  m.def("render", &Render, py::arg("options"), py::arg("reference"), py::arg("reference_name"), py::arg("dependent"),
        py::arg("dependent_name"), py::arg("transform"), py::arg("scene"), py::arg("progress"));
  m.def("pick", &Pick, py::arg("options"), py::arg("reference"), py::arg("reference_name"), py::arg("dependent"),
        py::arg("dependent_name"), py::arg("transform"), py::arg("scene"));
  m.def("read", &Read, py::arg("path"), py::arg("frame") = 0, py::arg("series") = "", py::arg("memory_limit") = "8G");
  m.def("register", [](const std::vector<std::string> & args) { RunCommand(&depvr::RunRegister, args); },
        py::arg("args"));
  m.def("read_transform", &ReadTransform, py::arg("path"));
  m.def("write_volume", &WriteVolume, py::arg("volume"), py::arg("path"));
  m.def("write_transform", &WriteTransformFile, py::arg("matrix"), py::arg("path"));
  m.def("read_picture", &ReadPicture, py::arg("path"));
  m.def("slices", [](const std::vector<std::string> & args) { RunCommand(&depvr::RunSlices, args); }, py::arg("args"));
}
