# C++ message and gRPC service code generated from the API contract (proto/uavrecon/v1).
# Headers are included as "uavrecon/v1/mission.pb.h".
set(proto_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${gen_dir})

set(proto_names mission service planner)
set(generated_sources)
foreach(proto_name ${proto_names})
  set(proto_file ${proto_dir}/uavrecon/v1/${proto_name}.proto)
  set(out_base ${gen_dir}/uavrecon/v1/${proto_name})
  add_custom_command(
    OUTPUT ${out_base}.pb.cc ${out_base}.pb.h ${out_base}.grpc.pb.cc ${out_base}.grpc.pb.h
    COMMAND protobuf::protoc
      --proto_path=${proto_dir}
      --cpp_out=${gen_dir}
      --grpc_out=${gen_dir}
      --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
      ${proto_file}
    DEPENDS ${proto_file} protobuf::protoc gRPC::grpc_cpp_plugin
    COMMENT "protoc ${proto_name}.proto"
    VERBATIM)
  list(APPEND generated_sources ${out_base}.pb.cc ${out_base}.grpc.pb.cc)
endforeach()

# The generated code, plus the few hand-written helpers that belong to the contract and that
# every library using it needs (included by path: "proto/artifact_kinds.h"). Only the helpers
# get our warnings; generated code is compiled without -Werror.
set(helper_sources artifact_kinds.cc json.cc digest.cc)
add_library(uavrecon_proto STATIC ${generated_sources} ${helper_sources})
target_include_directories(uavrecon_proto PUBLIC ${gen_dir} ${PROJECT_SOURCE_DIR})
find_package(OpenSSL REQUIRED)
target_link_libraries(uavrecon_proto PUBLIC protobuf::libprotobuf gRPC::grpc++ absl::strings PRIVATE OpenSSL::Crypto)
set_source_files_properties(${helper_sources} PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Wpedantic;-Werror")
