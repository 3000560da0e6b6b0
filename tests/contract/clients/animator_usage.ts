// A typed client of the animator, generated from its /openapi.json by openapi-typescript
// (./animator.ts) and used through openapi-fetch; see nova_usage.ts for what tsc checks.
import createClient from "openapi-fetch";
import type { components, paths } from "./animator";

type GestureScript = components["schemas"]["GestureScript"];

export const animator = createClient<paths>({ baseUrl: "http://127.0.0.1:8002" });

const script: GestureScript = {
  schema_version: "1.0",
  speaker: "jl",
  generator: { name: "typed-client", version: "1" },
  duration: 2.0,
  units: [
    {
      gestures: [
        {
          lexeme: "Cup",
          handedness: "2H",
          handshape: "open-rlx",
          phase_structure: "prep+stroke",
          start: 0.4,
          end: 1.2,
          stroke: {
            end: 1.2,
            duration: 0.4,
            start_position: { height: "chest", distance: "close", radial: "front", hand_separation: 0.8 },
            end_position: { height: "chest", distance: "normal", radial: "front", hand_separation: 1.2 },
          },
        },
      ],
      retraction: { pose: "at-side", start: 1.2 },
    },
  ],
};

export async function clip(): Promise<ArrayBuffer> {
  const { error, response } = await animator.POST("/v1/clips", {
    body: { script, mode: "kinematic", format: "glb", fps: 30, character: "jl" },
    parseAs: "stream",
  });
  if (error !== undefined) {
    const pointers: string[] = (error.errors ?? []).map((field) => field.pointer);
    throw new Error(`${error.detail} at ${pointers.join(", ")}`);
  }
  return response.arrayBuffer();
}

export async function dofCount(id: string): Promise<number> {
  const { data, error } = await animator.GET("/v1/characters/{character_id}", {
    params: { path: { character_id: id } },
  });
  if (error !== undefined) {
    throw new Error(error.detail);
  }
  if (typeof data === "string") {
    // The same route gives the character as a .vrm with ?format=vrm.
    throw new Error("expected the JSON description, got a .vrm");
  }
  const joints: string[] = data.skeleton.joints.map((joint) => joint.name);
  return data.skeleton.dof_count + joints.length * 0;
}

export async function animatedLexemes(character: string): Promise<string[]> {
  const { data } = await animator.GET("/v1/lexicon", { params: { query: { character } } });
  return (data?.lexemes ?? []).map((lexeme) => `${lexeme.name}: ${lexeme.tension}`);
}

export async function mjcf(id: string): Promise<string | undefined> {
  const { data } = await animator.GET("/v1/characters/{character_id}/mjcf", {
    params: { path: { character_id: id } },
    parseAs: "text",
  });
  return data;
}

export function forbidden(): void {
  // @ts-expect-error `mode` is kinematic or dynamic
  void animator.POST("/v1/clips", { body: { script, mode: "ballistic" } });
  // @ts-expect-error a ClipRequest needs its script
  void animator.POST("/v1/clips", { body: { mode: "kinematic" } });
  // @ts-expect-error fps is a number
  void animator.POST("/v1/clips", { body: { script, fps: "fast" } });
}
