// The extension module cagebench._cagebench: the cagebench command line run in a child process
// (so that every stage can be interrupted and nothing the commands print mixes with Python's
// output), NumPy arrays to and from mesh files, and the commands' list and help. The Python
// package (python/cagebench/__init__.py) builds on it.

#include "cagebench/base/error.hpp"
#include "cagebench/bench/command_line.hpp"
#include "cagebench/mesh/io.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace py = pybind11;

namespace {

// What one run of the command line gave.
struct CommandOutcome {
  int exit_code = 0;
  py::bytes out;    // what the command printed on stdout
  std::string err;  // and on stderr
};

// A pipe's two ends, closed when the object goes.
struct Pipe {
  int read_end = -1, write_end = -1;
  Pipe() {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("cannot create a pipe");
    read_end = fds[0];
    write_end = fds[1];
  }
  ~Pipe() {
    if (read_end >= 0) close(read_end);
    if (write_end >= 0) close(write_end);
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
};

// Reads what is available on `fd` into `into`; false at end of file.
bool drain(int fd, std::string& into) {
  char buffer[65536];
  const ssize_t n = read(fd, buffer, sizeof buffer);
  if (n > 0) {
    into.append(buffer, static_cast<std::size_t>(n));
    return true;
  }
  return n < 0 && (errno == EINTR || errno == EAGAIN);
}

// Runs `cagebench ARGS...` as the program would, in a forked child process; waits with the GIL
// released, checking every 50 ms for a signal (Ctrl-C), which kills the child and raises in
// Python (KeyboardInterrupt). The child shares this process's memory as it was at the call and
// never runs Python code.
CommandOutcome run_command(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"cagebench"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  Pipe out, err;
  std::fflush(nullptr);
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start the command: fork failed");
  if (pid == 0) {
    dup2(out.write_end, STDOUT_FILENO);
    dup2(err.write_end, STDERR_FILENO);
    close(out.read_end);
    close(err.read_end);
    int code = 1;
    try {
      code = cagebench::cli::run_command_line(static_cast<int>(argv.size()) - 1, argv.data());
    } catch (...) {
      std::fputs("cagebench: internal error: unexpected exception\n", stderr);
    }
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    _exit(code);
  }
  close(out.write_end);
  close(err.write_end);
  out.write_end = err.write_end = -1;
  std::string out_text, err_text;
  bool out_open = true, err_open = true;
  while (out_open || err_open) {
    {
      py::gil_scoped_release release;
      pollfd fds[2] = {{out_open ? out.read_end : -1, POLLIN, 0},
                       {err_open ? err.read_end : -1, POLLIN, 0}};
      if (poll(fds, 2, 50) > 0) {
        if (fds[0].revents) out_open = drain(out.read_end, out_text);
        if (fds[1].revents) err_open = drain(err.read_end, err_text);
      }
    }
    if (PyErr_CheckSignals() != 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      throw py::error_already_set();
    }
  }
  int status = 0;
  {
    py::gil_scoped_release release;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  CommandOutcome outcome;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  if (WIFSIGNALED(status))
    err_text += "cagebench: internal error: the command died of signal " +
                std::to_string(WTERMSIG(status)) + "\n";
  outcome.out = py::bytes(out_text);
  outcome.err = err_text;
  return outcome;
}

using Vertices = py::array;
using Faces = py::array;

// The mesh held by V (float64, n x 3) and F (integers, m x 3); ValueError naming the array and
// what is wrong with its shape or type.
cagebench::SurfaceMesh mesh_from_arrays(const py::array& vertices, const py::array& faces) {
  auto shape_text = [](const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
  };
  if (vertices.ndim() != 2 || vertices.shape(1) != 3)
    throw py::value_error("V: expected an array of shape (n, 3), got shape " +
                          shape_text(vertices));
  if (!vertices.dtype().is(py::dtype::of<double>()))
    throw py::value_error("V: expected dtype float64, got " +
                          py::str(vertices.dtype()).cast<std::string>());
  if (faces.ndim() != 2 || faces.shape(1) != 3)
    throw py::value_error("F: expected an array of shape (m, 3), got shape " + shape_text(faces));
  const char kind = faces.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw py::value_error("F: expected an integer dtype (int32, int64, ...), got " +
                          py::str(faces.dtype()).cast<std::string>());
  cagebench::SurfaceMesh mesh;
  const auto v_array = py::array_t<double, py::array::forcecast>::ensure(vertices);
  const auto v = v_array.unchecked<2>();
  mesh.vertices.resize(static_cast<std::size_t>(v.shape(0)));
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    mesh.vertices[static_cast<std::size_t>(i)] = {v(i, 0), v(i, 1), v(i, 2)};
  const auto f_array = py::array_t<std::int64_t, py::array::forcecast>::ensure(faces);
  if (!f_array) throw py::value_error("F: cannot be read as int64");
  const auto f = f_array.unchecked<2>();
  mesh.faces.resize(static_cast<std::size_t>(f.shape(0)));
  const auto n = static_cast<std::int64_t>(mesh.vertices.size());
  for (py::ssize_t i = 0; i < f.shape(0); ++i)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t index = f(i, k);
      if (index < 0 || index >= n)
        throw py::value_error("F: face " + std::to_string(i) + " names vertex " +
                              std::to_string(index) + ", but V has " + std::to_string(n) +
                              " vertices");
      mesh.faces[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] =
          static_cast<int>(index);
    }
  return mesh;
}

// Writes (V, F) as the mesh file `path` (OFF keeps every bit of a float64), checked as any mesh
// read: InputError for a coordinate that is not finite.
void write_arrays(const py::array& vertices, const py::array& faces, const std::string& path) {
  const cagebench::SurfaceMesh mesh = mesh_from_arrays(vertices, faces);
  cagebench::validate_mesh(mesh, "V");
  py::gil_scoped_release release;
  cagebench::write_mesh(path, mesh);
}

// The mesh file `path` as (V float64 n x 3, F int64 m x 3).
std::tuple<py::array_t<double>, py::array_t<std::int64_t>> read_arrays(const std::string& path) {
  cagebench::SurfaceMesh mesh;
  {
    py::gil_scoped_release release;
    mesh = cagebench::read_mesh(path);
  }
  py::array_t<double> v({static_cast<py::ssize_t>(mesh.vertices.size()), py::ssize_t{3}});
  auto vw = v.mutable_unchecked<2>();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) vw(static_cast<py::ssize_t>(i), k) = mesh.vertices[i][k];
  py::array_t<std::int64_t> f({static_cast<py::ssize_t>(mesh.faces.size()), py::ssize_t{3}});
  auto fw = f.mutable_unchecked<2>();
  for (std::size_t i = 0; i < mesh.faces.size(); ++i)
    for (int k = 0; k < 3; ++k)
      fw(static_cast<py::ssize_t>(i), k) = mesh.faces[i][static_cast<std::size_t>(k)];
  return {v, f};
}

}  // namespace

PYBIND11_MODULE(_cagebench, m) {
  m.doc() = "The cagebench command line and mesh arrays (used by the cagebench package).";
  static py::exception<cagebench::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cagebench::InputError& e) {
      input_error(e.what());
    }
  });
  py::class_<CommandOutcome>(m, "CommandOutcome")
      .def_readonly("exit_code", &CommandOutcome::exit_code)
      .def_readonly("out", &CommandOutcome::out)
      .def_readonly("err", &CommandOutcome::err);
  m.def("run", &run_command, py::arg("args"),
        "Runs `cagebench ARGS...` in a child process (interruptible with Ctrl-C); returns its "
        "exit code, stdout (bytes) and stderr (text).");
  m.def("write_arrays", &write_arrays, py::arg("V"), py::arg("F"), py::arg("path"),
        "Writes V (float64, n x 3) and F (integers, m x 3) as the mesh file `path`; ValueError "
        "for a wrong shape, dtype or face index.");
  m.def("read_arrays", &read_arrays, py::arg("path"),
        "Reads a mesh file as (V float64 n x 3, F int64 m x 3).");
  m.def("commands", &cagebench::cli::command_list,
        "The command line's subcommands: (name, description) in --help order.");
  m.def("command_help", &cagebench::cli::command_help, py::arg("name"),
        "The --help text of a subcommand.");
}
