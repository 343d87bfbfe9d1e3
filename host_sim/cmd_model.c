/* cmd_model.c - biped-model: placeholder until the model inspection command lands */
/* SPDX-License-Identifier: MIT */
#include <stdio.h>
#include "model.h"
int main(void)
{
    printf("biped-model: %s\n", model_strerror(model_params_validate(&MODEL_PARAMS_DEFAULT)));
    return 0;
}
