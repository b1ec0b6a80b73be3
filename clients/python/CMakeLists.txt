# The Python package `uavrecon` (client of ReconService, base of external planners), laid out
# in ${CMAKE_BINARY_DIR}/python: the sources copied from here, and the message and service
# modules generated from proto/uavrecon/v1 by protoc with protobuf-compiler-grpc's
# grpc_python_plugin (Debian's python3-protobuf and python3-grpcio import them). Point
# PYTHONPATH at build/python.
find_program(UAVRECON_GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(NOT UAVRECON_GRPC_PYTHON_PLUGIN)
  message(WARNING "grpc_python_plugin not found (protobuf-compiler-grpc): the Python package is not built")
  return()
endif()

set(python_root ${CMAKE_BINARY_DIR}/python)
set(proto_root ${PROJECT_SOURCE_DIR}/proto)
set(package_dir ${python_root}/uavrecon)
set(generated)
foreach(proto_name mission service planner)
  set(proto_file ${proto_root}/uavrecon/v1/${proto_name}.proto)
  set(out ${package_dir}/v1/${proto_name}_pb2.py ${package_dir}/v1/${proto_name}_pb2_grpc.py)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${package_dir}/v1
    COMMAND protobuf::protoc --proto_path=${proto_root} --python_out=${python_root}
            --grpc_python_out=${python_root} --plugin=protoc-gen-grpc_python=${UAVRECON_GRPC_PYTHON_PLUGIN}
            ${proto_file}
    DEPENDS ${proto_file} protobuf::protoc
    COMMENT "protoc (Python) ${proto_name}.proto"
    VERBATIM)
  list(APPEND generated ${out})
endforeach()

set(copied)
foreach(source uavrecon/__init__.py uavrecon/client.py uavrecon/planner.py)
  add_custom_command(
    OUTPUT ${python_root}/${source}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${source} ${python_root}/${source}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${source}
    VERBATIM)
  list(APPEND copied ${python_root}/${source})
endforeach()
add_custom_command(
  OUTPUT ${package_dir}/v1/__init__.py
  COMMAND ${CMAKE_COMMAND} -E make_directory ${package_dir}/v1
  COMMAND ${CMAKE_COMMAND} -E touch ${package_dir}/v1/__init__.py
  VERBATIM)

add_custom_target(uavrecon_python ALL DEPENDS ${generated} ${copied} ${package_dir}/v1/__init__.py)
