/* ABI check of the FMI 3.0 exports (tests/python/test_c_abi.py): every function that fmpy's
 * copy of the official fmi3Functions.h declares is assigned to the standard's function-pointer
 * type, and linking against libcrf.so proves that all 75 are exported under those names. */
#include <stdio.h>

#include "fmi3Functions.h"

#define CHECK(name) name##TYPE *name##_ptr = &name; table[n++] = (const void *)(size_t)name##_ptr

int main(void) {
    const void *table[128];
    int n = 0;
    CHECK(fmi3ActivateModelPartition); CHECK(fmi3CompletedIntegratorStep);
    CHECK(fmi3DeserializeFMUState); CHECK(fmi3DoStep); CHECK(fmi3EnterConfigurationMode);
    CHECK(fmi3EnterContinuousTimeMode); CHECK(fmi3EnterEventMode);
    CHECK(fmi3EnterInitializationMode); CHECK(fmi3EnterStepMode); CHECK(fmi3EvaluateDiscreteStates);
    CHECK(fmi3ExitConfigurationMode); CHECK(fmi3ExitInitializationMode); CHECK(fmi3FreeFMUState);
    CHECK(fmi3FreeInstance); CHECK(fmi3GetAdjointDerivative); CHECK(fmi3GetBinary);
    CHECK(fmi3GetBoolean); CHECK(fmi3GetClock); CHECK(fmi3GetContinuousStateDerivatives);
    CHECK(fmi3GetContinuousStates); CHECK(fmi3GetDirectionalDerivative);
    CHECK(fmi3GetEventIndicators); CHECK(fmi3GetFMUState); CHECK(fmi3GetFloat32);
    CHECK(fmi3GetFloat64); CHECK(fmi3GetInt16); CHECK(fmi3GetInt32); CHECK(fmi3GetInt64);
    CHECK(fmi3GetInt8); CHECK(fmi3GetIntervalDecimal); CHECK(fmi3GetIntervalFraction);
    CHECK(fmi3GetNominalsOfContinuousStates); CHECK(fmi3GetNumberOfContinuousStates);
    CHECK(fmi3GetNumberOfEventIndicators); CHECK(fmi3GetNumberOfVariableDependencies);
    CHECK(fmi3GetOutputDerivatives); CHECK(fmi3GetShiftDecimal); CHECK(fmi3GetShiftFraction);
    CHECK(fmi3GetString); CHECK(fmi3GetUInt16); CHECK(fmi3GetUInt32); CHECK(fmi3GetUInt64);
    CHECK(fmi3GetUInt8); CHECK(fmi3GetVariableDependencies); CHECK(fmi3GetVersion);
    CHECK(fmi3InstantiateCoSimulation); CHECK(fmi3InstantiateModelExchange);
    CHECK(fmi3InstantiateScheduledExecution); CHECK(fmi3Reset); CHECK(fmi3SerializeFMUState);
    CHECK(fmi3SerializedFMUStateSize); CHECK(fmi3SetBinary); CHECK(fmi3SetBoolean);
    CHECK(fmi3SetClock); CHECK(fmi3SetContinuousStates); CHECK(fmi3SetDebugLogging);
    CHECK(fmi3SetFMUState); CHECK(fmi3SetFloat32); CHECK(fmi3SetFloat64); CHECK(fmi3SetInt16);
    CHECK(fmi3SetInt32); CHECK(fmi3SetInt64); CHECK(fmi3SetInt8); CHECK(fmi3SetIntervalDecimal);
    CHECK(fmi3SetIntervalFraction); CHECK(fmi3SetShiftDecimal); CHECK(fmi3SetShiftFraction);
    CHECK(fmi3SetString); CHECK(fmi3SetTime); CHECK(fmi3SetUInt16); CHECK(fmi3SetUInt32);
    CHECK(fmi3SetUInt64); CHECK(fmi3SetUInt8); CHECK(fmi3Terminate);
    CHECK(fmi3UpdateDiscreteStates);
    for (int i = 0; i < n; i++) {
        if (!table[i]) return 1;
    }
    printf("%d %s\n", n, fmi3GetVersion());
    return 0;
}
