cdds_test(nn_mlp_test LABEL unit SOURCES mlp_test.cpp LIBS cdds_nn)
cdds_test(nn_adam_test LABEL unit SOURCES adam_test.cpp LIBS cdds_nn)
cdds_test(nn_ordered_gemm_test LABEL unit SOURCES ordered_gemm_test.cpp LIBS cdds_nn)
