// Status codes as Python exceptions. One hierarchy, registered once:
//
//   mocapdb.Error                 every failure of the C++ API
//     NotFoundError               also a KeyError (db["missing"])
//     FileNotFoundError           also the builtin FileNotFoundError (a missing file)
//     CorruptionError             a damaged file: message names offset and structure
//     InvalidArgumentError        also a ValueError (bad query text, bad range)
//     IOError                     also an OSError
//     NotSupportedError           also a NotImplementedError
//     BusyError                   another writer holds the database
//     ResourceExhaustedError      a query passed its memory or time budget
//
// The message is the C++ Status message unchanged ("006_02.bvh:41:17: ...").
#include <Python.h>

#include <cerrno>

#include "python/binding.h"

namespace mocapdb::python {
namespace {

struct ErrorClasses {
  PyObject* base = nullptr;
  PyObject* not_found = nullptr;
  PyObject* file_not_found = nullptr;
  PyObject* corruption = nullptr;
  PyObject* invalid_argument = nullptr;
  PyObject* io = nullptr;
  PyObject* not_supported = nullptr;
  PyObject* busy = nullptr;
  PyObject* resource_exhausted = nullptr;
};
// Module-lifetime references (the module keeps them too); never freed, as
// pybind11's own registered exceptions are not.
ErrorClasses classes;

PyObject* NewError(py::module_& m, const char* name, PyObject* base, PyObject* builtin,
                   const char* doc) {
  std::string qualified = std::string("mocapdb.") + name;
  PyObject* bases = builtin ? PyTuple_Pack(2, base, builtin) : PyTuple_Pack(1, base);
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  Py_DECREF(bases);
  if (type == nullptr) throw py::error_already_set();
  m.attr(name) = py::handle(type);
  return type;
}

PyObject* ClassOf(Status::Code code) {
  switch (code) {
    case Status::Code::kNotFound:
      return classes.not_found;
    case Status::Code::kCorruption:
      return classes.corruption;
    case Status::Code::kInvalidArgument:
      return classes.invalid_argument;
    case Status::Code::kIOError:
      return classes.io;
    case Status::Code::kNotSupported:
      return classes.not_supported;
    case Status::Code::kBusy:
      return classes.busy;
    case Status::Code::kResourceExhausted:
      return classes.resource_exhausted;
    case Status::Code::kOk:
      break;
  }
  return classes.base;
}

}  // namespace

void RegisterErrors(py::module_& m) {
  PyObject* error_doc_base = PyExc_Exception;
  classes.base = PyErr_NewExceptionWithDoc(
      "mocapdb.Error", "Base class of every error reported by the mocapdb library.", error_doc_base,
      nullptr);
  if (classes.base == nullptr) throw py::error_already_set();
  m.attr("Error") = py::handle(classes.base);
  classes.not_found = NewError(m, "NotFoundError", classes.base, PyExc_KeyError,
                               "No motion, section or file of that name.");
  classes.file_not_found = NewError(m, "FileNotFoundError", classes.base, PyExc_FileNotFoundError,
                                    "A file named does not exist (errno ENOENT, `filename` set).");
  classes.corruption = NewError(m, "CorruptionError", classes.base, nullptr,
                                "The database is damaged; the message names offset and structure.");
  classes.invalid_argument = NewError(m, "InvalidArgumentError", classes.base, PyExc_ValueError,
                                      "A bad argument or input text (file:line:col).");
  classes.io =
      NewError(m, "IOError", classes.base, PyExc_OSError, "Reading or writing a file failed.");
  classes.not_supported =
      NewError(m, "NotSupportedError", classes.base, PyExc_NotImplementedError,
               "The operation does not apply (e.g. a view of a compressed motion).");
  classes.resource_exhausted =
      NewError(m, "ResourceExhaustedError", classes.base, nullptr,
               "An operation passed its budget (a query's memory or time limit).");
  classes.busy =
      NewError(m, "BusyError", classes.base, nullptr, "Another writer holds the database lock.");

  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const MissingFileError& error) {
      PyObject* arguments =
          Py_BuildValue("(iss)", ENOENT, "No such file or directory", error.path().c_str());
      if (arguments == nullptr) return;
      PyErr_SetObject(classes.file_not_found, arguments);
      Py_DECREF(arguments);
    } catch (const StatusError& error) {
      std::string message(error.status().message());
      PyErr_SetString(ClassOf(error.status().code()), message.c_str());
    }
  });
}

}  // namespace mocapdb::python
