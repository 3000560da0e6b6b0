// A typed client of NOVA, generated from its /openapi.json by openapi-typescript (./nova.ts) and
// used through openapi-fetch. tsc --strict must accept this file: the calls are the documented
// ones; each @ts-expect-error line is a call the contract forbids, so a schema that lost its
// types (everything `any`) fails the build as well.
import createClient from "openapi-fetch";
import type { components, paths } from "./nova";

type Problem = components["schemas"]["Problem"];
type GestureScript = components["schemas"]["GestureScript"];

export const nova = createClient<paths>({ baseUrl: "http://127.0.0.1:8001" });

export async function planMarkup(): Promise<GestureScript | Problem> {
  const { data, error } = await nova.POST("/v1/scripts", {
    body: {
      speaker: "jl",
      seed: 7,
      speech: { format: "markup", language: "en", document: "During the battle [rebel spies *fled*.]" },
      options: { selection: "sample" },
    },
  });
  if (error !== undefined) {
    const detail: string = error.detail;
    const status: number = error.status;
    return { ...error, detail: `${status}: ${detail}` };
  }
  if (typeof data === "string") {
    // The text form of the paper's appendix (Accept: text/x-gesture-script).
    throw new Error(`expected JSON, got the text form: ${data.slice(0, 40)}`);
  }
  const lexemes: string[] = (data.units ?? []).flatMap((unit) =>
    unit.gestures.map((gesture) => gesture.lexeme),
  );
  console.log(lexemes.join(" "));
  return data;
}

export async function speakerSummary(id: string): Promise<number> {
  const { data, error } = await nova.GET("/v1/speakers/{speaker_id}", {
    params: { path: { speaker_id: id } },
  });
  if (error !== undefined) {
    const valid: unknown = error["valid"];
    throw new Error(`${error.title}: ${error.detail} ${String(valid)}`);
  }
  const count: number = data.gesture_count;
  return count + data.unit_count;
}

export async function speakerIds(): Promise<string[]> {
  const { data } = await nova.GET("/v1/speakers");
  return (data?.speakers ?? []).map((summary) => summary.speaker);
}

export async function animateGlb(): Promise<string | null> {
  const { response } = await nova.POST("/v1/animate", {
    body: {
      speaker: "mr",
      speech: { format: "text", language: "de", document: "Guten Abend." },
      animation: { mode: "kinematic", format: "glb", fps: 30, character: "mr" },
    },
    parseAs: "stream",
  });
  return response.headers.get("content-disposition");
}

export async function lexemeNames(): Promise<string[]> {
  const { data } = await nova.GET("/v1/lexicon");
  return (data?.lexemes ?? []).filter((entry) => entry.animated).map((entry) => entry.name);
}

export function forbidden(): void {
  // @ts-expect-error `speaker` is a string
  void nova.POST("/v1/scripts", { body: { speaker: 7, speech: { format: "text", language: "en", document: "x" } } });
  // @ts-expect-error a speech format the contract does not know
  void nova.POST("/v1/scripts", { body: { speaker: "jl", speech: { format: "mp3", document: "x" } } });
  // @ts-expect-error the path parameter is required
  void nova.GET("/v1/speakers/{speaker_id}", {});
  // @ts-expect-error no such route
  void nova.GET("/v1/speaker");
}
