# proto: the versioned service definition (wheelset.v1), generated at build time (never
# committed) into the build tree: C++ as the library wheelset_proto, Python stubs under
# ${CMAKE_CURRENT_BINARY_DIR}/python (target wheelset_proto_python, part of ALL). See README.md.
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)          # CMake's FindProtobuf module: protobuf::protoc, protobuf::libprotobuf
find_package(gRPC CONFIG REQUIRED)       # gRPC::grpc++, gRPC::grpc++_reflection, gRPC::grpc_cpp_plugin

set(WHEELSET_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(WHEELSET_PROTO ${WHEELSET_PROTO_DIR}/wheelset/v1/wheelset.proto)
set(WHEELSET_PROTO_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/cpp)
set(WHEELSET_PROTO_PY_DIR ${CMAKE_CURRENT_BINARY_DIR}/python)
set(WHEELSET_PROTO_GEN
    ${WHEELSET_PROTO_CPP_DIR}/wheelset/v1/wheelset.pb.cc ${WHEELSET_PROTO_CPP_DIR}/wheelset/v1/wheelset.pb.h
    ${WHEELSET_PROTO_CPP_DIR}/wheelset/v1/wheelset.grpc.pb.cc ${WHEELSET_PROTO_CPP_DIR}/wheelset/v1/wheelset.grpc.pb.h)

add_custom_command(
  OUTPUT ${WHEELSET_PROTO_GEN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${WHEELSET_PROTO_CPP_DIR}
  COMMAND protobuf::protoc -I ${WHEELSET_PROTO_DIR}
          --cpp_out=${WHEELSET_PROTO_CPP_DIR} --grpc_out=${WHEELSET_PROTO_CPP_DIR}
          --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
          ${WHEELSET_PROTO}
  DEPENDS ${WHEELSET_PROTO} protobuf::protoc gRPC::grpc_cpp_plugin
  COMMENT "Generating C++ code for wheelset/v1/wheelset.proto")

add_library(wheelset_proto ${WHEELSET_PROTO_GEN})
# SYSTEM: the generated headers are not ours to keep warning-free.
target_include_directories(wheelset_proto SYSTEM PUBLIC ${WHEELSET_PROTO_CPP_DIR})
target_link_libraries(wheelset_proto PUBLIC protobuf::libprotobuf gRPC::grpc++ Threads::Threads)
# Generated code is not ours: no -Werror (nor the pedantic warnings) on it.
set_source_files_properties(${WHEELSET_PROTO_GEN} PROPERTIES COMPILE_OPTIONS "-Wno-error;-w")

# Python stubs for the clients and the end-to-end tests (run with /usr/bin/python3 and Debian's
# grpcio): wheelset/v1/wheelset_pb2{,_grpc}.py, plus grpc.health.v1 and grpc.reflection.v1alpha
# from /usr/share/grpc-proto (Debian ships no Python packages for them).
set(WHEELSET_GRPC_PROTO_DIR /usr/share/grpc-proto)
set(WHEELSET_PROTO_PY_GEN
    ${WHEELSET_PROTO_PY_DIR}/wheelset/v1/wheelset_pb2.py ${WHEELSET_PROTO_PY_DIR}/wheelset/v1/wheelset_pb2_grpc.py
    ${WHEELSET_PROTO_PY_DIR}/grpc_health/v1/health_pb2.py ${WHEELSET_PROTO_PY_DIR}/grpc_health/v1/health_pb2_grpc.py)
set(WHEELSET_PY_PROTOC_ARGS --python_out=${WHEELSET_PROTO_PY_DIR} --grpc_python_out=${WHEELSET_PROTO_PY_DIR}
    --plugin=protoc-gen-grpc_python=/usr/bin/grpc_python_plugin)
add_custom_command(
  OUTPUT ${WHEELSET_PROTO_PY_GEN}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${WHEELSET_PROTO_PY_DIR}
  COMMAND protobuf::protoc -I ${WHEELSET_PROTO_DIR} ${WHEELSET_PY_PROTOC_ARGS} ${WHEELSET_PROTO}
  # Health and reflection: copied under a package of their own (grpc_health, grpc_reflection) so
  # that they do not shadow the grpc module itself.
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/grpc_src/grpc_health/v1
          ${CMAKE_CURRENT_BINARY_DIR}/grpc_src/grpc_reflection/v1alpha
  COMMAND ${CMAKE_COMMAND} -E copy ${WHEELSET_GRPC_PROTO_DIR}/grpc/health/v1/health.proto
          ${CMAKE_CURRENT_BINARY_DIR}/grpc_src/grpc_health/v1/health.proto
  COMMAND ${CMAKE_COMMAND} -E copy ${WHEELSET_GRPC_PROTO_DIR}/grpc/reflection/v1alpha/reflection.proto
          ${CMAKE_CURRENT_BINARY_DIR}/grpc_src/grpc_reflection/v1alpha/reflection.proto
  COMMAND protobuf::protoc -I ${CMAKE_CURRENT_BINARY_DIR}/grpc_src ${WHEELSET_PY_PROTOC_ARGS}
          ${CMAKE_CURRENT_BINARY_DIR}/grpc_src/grpc_health/v1/health.proto
          ${CMAKE_CURRENT_BINARY_DIR}/grpc_src/grpc_reflection/v1alpha/reflection.proto
  DEPENDS ${WHEELSET_PROTO} protobuf::protoc
  COMMENT "Generating Python stubs for wheelset.v1, grpc.health.v1 and grpc.reflection.v1alpha")
add_custom_target(wheelset_proto_python ALL DEPENDS ${WHEELSET_PROTO_PY_GEN})
# Where the Python stubs are, for tests and clients (PYTHONPATH).
set(WHEELSET_PROTO_PYTHON_DIR ${WHEELSET_PROTO_PY_DIR} CACHE INTERNAL "Generated Python stubs of wheelset.v1")

# Conversions between the library's types and the messages, for the clients (convert/).
add_library(wheelset_proto_convert convert/report_message.cpp convert/result_assembly.cpp convert/library_versions.cpp
            convert/design_message.cpp)
target_include_directories(wheelset_proto_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/convert)
target_link_libraries(wheelset_proto_convert PUBLIC wheelset_proto wheelset_solver wheelset_evaluation)
