/* ABI check (tests/python/test_c_abi.py): the official FMI 2.0 headers and our generated
 * declarations in one translation unit. A C redeclaration must be compatible with the first, so
 * this compiles only if every one of our 44 exports has exactly the standard's type; each is then
 * also assigned to the standard's function-pointer type, and linking against libcrf.so proves
 * that all 44 are exported (the common functions, Model Exchange's and Co-Simulation's). */
#include <stdio.h>

#include "fmi2Functions.h"
#include "crf_fmi2.h"

#define CHECK(name) name##TYPE *name##_ptr = &name; table[n++] = (const void *)(size_t)name##_ptr

int main(void) {
    const void *table[64];
    int n = 0;
    CHECK(fmi2GetTypesPlatform); CHECK(fmi2GetVersion); CHECK(fmi2SetDebugLogging);
    CHECK(fmi2Instantiate); CHECK(fmi2FreeInstance); CHECK(fmi2SetupExperiment);
    CHECK(fmi2EnterInitializationMode); CHECK(fmi2ExitInitializationMode); CHECK(fmi2Terminate);
    CHECK(fmi2Reset); CHECK(fmi2GetReal); CHECK(fmi2GetInteger); CHECK(fmi2GetBoolean);
    CHECK(fmi2GetString); CHECK(fmi2SetReal); CHECK(fmi2SetInteger); CHECK(fmi2SetBoolean);
    CHECK(fmi2SetString); CHECK(fmi2GetFMUstate); CHECK(fmi2SetFMUstate); CHECK(fmi2FreeFMUstate);
    CHECK(fmi2SerializedFMUstateSize); CHECK(fmi2SerializeFMUstate); CHECK(fmi2DeSerializeFMUstate);
    CHECK(fmi2GetDirectionalDerivative); CHECK(fmi2EnterEventMode); CHECK(fmi2NewDiscreteStates);
    CHECK(fmi2EnterContinuousTimeMode); CHECK(fmi2CompletedIntegratorStep); CHECK(fmi2SetTime);
    CHECK(fmi2SetContinuousStates); CHECK(fmi2GetDerivatives); CHECK(fmi2GetEventIndicators);
    CHECK(fmi2GetContinuousStates); CHECK(fmi2GetNominalsOfContinuousStates);
    CHECK(fmi2SetRealInputDerivatives);
    CHECK(fmi2GetRealOutputDerivatives); CHECK(fmi2DoStep); CHECK(fmi2CancelStep);
    CHECK(fmi2GetStatus); CHECK(fmi2GetRealStatus); CHECK(fmi2GetIntegerStatus);
    CHECK(fmi2GetBooleanStatus); CHECK(fmi2GetStringStatus);
    for (int i = 0; i < n; i++) {
        if (!table[i]) return 1;
    }
    printf("%d %s %s\n", n, fmi2GetVersion(), fmi2GetTypesPlatform());
    return 0;
}
